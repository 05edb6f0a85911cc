run: {name: dup, end_time: 1.0e-6, seed: 1}
time:
  dt_fluid: 1.0e-8
  dt_dem: 1.0e-10
  dt_fluid: 2.0e-8
time: {dt_fluid: 1.0e-8}
? [complex, key]
: 1
checkpoint: {every_windows: 0, keep: 3}
