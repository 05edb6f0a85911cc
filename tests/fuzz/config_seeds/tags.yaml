%YAML 1.2
--- !!map
run: !!str {end_time: !custom 1.0}
"time": {'dt_fluid': "1e-8", dt_dem: |
    1e-10
  }
services: {fluid: {command: [mock_fluid, ~, ""], endpoint: "tcp://0.0.0.0:5555"}, dem: null}
...
--- second: document
