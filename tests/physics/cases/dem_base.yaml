# Base setup for the DEM verification tests (tests/physics/test_dem_physics.cpp): the
# study's lignin particle and ceramic grain (docs/case.md), a small periodic box, no
# insertion, no gravity. Each test changes what it needs in code and says why.
run:
  name: dem_physics
  end_time: 1.0e-8
time:
  dt_fluid: 1.0e-8
  dt_dem: 1.0e-10
services:
  fluid: {command: [mock_fluid]}
  dem: {command: [dem_service]}
domain:
  lo: [0.0, 0.0, 0.0]
  hi: [20.0e-6, 20.0e-6, 20.0e-6]
  fluid_sides: periodic
  particle_sides: periodic
materials:
  particle: {name: lignin, density: 1451.0, shear_modulus: 2.0e7, poisson_ratio: 0.25}
  grain: {name: ceramic, density: 3100.0, shear_modulus: 7.0e10, poisson_ratio: 0.2}
grains:
  spheres: []
fluid:
  density: 1004.0
  viscosity: 1.467e-3
  inlet_velocity: 0.0
  grid: {nx: 4, ny: 4, nz: 4}
dem:
  particle_diameter: 1.0e-6
  contact: {normal: jkr, damping: hertz_mindlin, tangential: mindlin, rolling: cdt}
  particle_particle: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 0.6}
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, surface_energy: 1.0}
  insertion: {plane_z: 1.0e-5, rate: 1.0, total: 0, end_time: 0.0, velocity: [0.0, 0.0, 0.0]}
