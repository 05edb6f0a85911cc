# Case for fluid_bench (issue 4, item 7): the study's box (20 x 20 x 60 um) with the default
# grain, black liquor at the likelier viscosity, inlet 0.5 m/s, dt 1e-8 s; the same case as
# the reference OpenFOAM deck (reference-bench/cfd/mkcase.sh ... pisoFoam GAMG 1), whose
# solver settings the fluid.solver block mirrors (2 PISO correctors, p tolerance 1e-6 with
# relTol 0.05 on the first corrector and 0 on the last, U tolerance 1e-5). The bench
# replaces the cell counts with --nx --ny --nz. No particles.
run:
  name: fluid_bench
  end_time: 1.0e-8
  seed: 1
time:
  dt_fluid: 1.0e-8
  dt_dem: 1.0e-10
services:
  fluid: {command: [fluid_service]}
  dem: {command: [mock_dem]}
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
  grid: {nx: 29, ny: 29, nz: 86}
  solver: {correctors: 2, pressure_tolerance: 1.0e-6, pressure_rel_tolerance: 0.05, momentum_tolerance: 1.0e-5}
dem:
  particle_diameter: 1.0e-6
  particle_particle: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 0.6}
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, surface_energy: 1.0}
  insertion: {plane_z: 2.0e-6, rate: 5.0e5, total: 0, end_time: 2.0e-3, velocity: [0.0, 0.0, 0.5]}
