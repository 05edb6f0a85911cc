run: {end_time: 1e12, seed: -1}
time: {dt_fluid: .nan, dt_dem: -.inf}
checkpoint: {every_windows: off, keep: 1e300}
supervision: {reply_timeout: 0x10, startup_timeout: 1e-400}
dem: {insertion: {total: 1e12, rate: 1e308, end_time: 1e308}}
domain: {lo: [0, 0], hi: [1e308, -1e308, nan]}
