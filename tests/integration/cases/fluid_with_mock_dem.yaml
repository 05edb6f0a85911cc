# fluid_service through the protocol against mock_dem (tests/integration/test_fluid_service.cpp):
# the study's box, grain and fluid on a coarse grid, particles inserted upstream of the
# grain by the mock and carried by the fluid, checkpoints every 100 windows.
run:
  name: fluid_with_mock_dem
  end_time: 3.0e-6
  seed: 777
time:
  dt_fluid: 1.0e-8
  dt_dem: 1.0e-10
services:
  fluid: {command: [fluid_service]}
  dem: {command: [mock_dem]}
checkpoint: {every_windows: 100, keep: 5}
supervision: {reply_timeout: 60, startup_timeout: 20}
output: {diagnostics_every_windows: 10, snapshot_every_windows: 150, progress_interval: 60}
domain:
  lo: [0.0, 0.0, 0.0]
  hi: [20.0e-6, 20.0e-6, 60.0e-6]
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
  grid: {nx: 12, ny: 12, nz: 36}
  kernel: {bandwidth: 1.0e-6}
dem:
  particle_diameter: 1.0e-6
  particle_particle: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 0.6}
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, surface_energy: 1.0}
  insertion:
    plane_z: 5.0e-6
    rate: 2.0e7
    total: 40
    end_time: 2.0e-6
    velocity: [0.0, 0.0, 0.5]
