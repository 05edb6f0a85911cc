# Base case of the backbone integration tests (tests/integration/test_backbone.cpp):
# the mocks, 600 windows, checkpoints every 200. Tests override keys of a copy.
run:
  name: mock_base
  end_time: 6.0e-6           # s: 600 windows
  seed: 12345
time:
  dt_fluid: 1.0e-8          # s, CFD step
  dt_dem: 1.0e-10           # s, DEM step: 100 sub-steps per window
coupling:
  scheme: serial
services:
  fluid:
    command: [mock_fluid]
    endpoint: ipc
  dem:
    command: [mock_dem]
    endpoint: ipc
checkpoint:
  every_windows: 200
  keep: 3
supervision:
  reply_timeout: 10
  startup_timeout: 10
  max_consecutive_failures: 3
output:
  diagnostics_every_windows: 10
  snapshot_every_windows: 200
  progress_interval: 60
domain:
  lo: [0.0, 0.0, 0.0]
  hi: [20.0e-6, 20.0e-6, 60.0e-6]
  fluid_sides: symmetry
  particle_sides: reflecting
gravity: [0.0, 0.0, 0.0]
materials:
  particle: {name: lignin, density: 1451.0, shear_modulus: 2.0e7, poisson_ratio: 0.25}
  grain: {name: ceramic, density: 3100.0, shear_modulus: 7.0e10, poisson_ratio: 0.2}
grains:
  spheres:
    - {centre: [10.0e-6, 10.0e-6, 30.0e-6], radius: 5.0e-6}
fluid:
  density: 1004.0
  viscosity: 1.467e-3
  inlet_velocity: 0.5
  grid: {nx: 8, ny: 8, nz: 24}
dem:
  particle_diameter: 1.0e-6
  particle_particle: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 0.6}
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, surface_energy: 1.0}
  insertion:
    plane_z: 4.0e-6          # beyond the fluid kernel's reach from the inlet (3 sigma + r), as in the study
    rate: 5.0e7             # particles per second (the study: 5e5; higher here to see some)
    total: 200
    end_time: 4.0e-6
    velocity: [0.0, 0.0, 0.5]
