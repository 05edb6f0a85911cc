# Capture of non-inertial, non-adhesive particles by the grain (issue 15;
# tests/physics/test_capture_physics.cpp, bench/capture_bench.cpp): the study_quick geometry,
# fluid and grid (one grain of 10 um in a 20 x 20 um cell with symmetry sides, 1.25 um cells)
# in the one-way frozen clean-bed flow; the particles are Hertz spheres without cohesion
# (capture = first contact with the grain) of a tiny density (1 kg/m^3: relaxation time
# rho d^2 / (18 mu) = 3.8e-11 s, Stokes number tau U / a_g = 4e-6 for d_p = 1 um), no
# rolling or sliding models (a captured particle is taken out at its first contact). The
# drivers add the particles themselves (insertion total 0) on a uniform grid of the plane
# z = 4 um and change d_p, the kernel bandwidth, the sampling, the grid and the density.
run:
  name: capture
  end_time: 1.0e-4
  seed: 15
time:
  dt_fluid: 1.0e-8          # s, one sample of the frozen field per window
  dt_dem: 1.0e-9            # s: no contact is resolved (first contact ends a path)
coupling:
  scheme: serial
services:
  fluid: {command: [fluid_service], endpoint: ipc}
  dem: {command: [dem_service], endpoint: ipc}
domain:
  lo: [0.0, 0.0, 0.0]
  hi: [20.0e-6, 20.0e-6, 60.0e-6]
  fluid_sides: symmetry
  particle_sides: reflecting
gravity: [0.0, 0.0, 0.0]
materials:
  particle: {name: tracer, density: 1.0, shear_modulus: 2.0e7, poisson_ratio: 0.25}
  grain: {name: ceramic, density: 3100.0, shear_modulus: 7.0e10, poisson_ratio: 0.2}
grains:
  spheres:
    - {centre: [10.0e-6, 10.0e-6, 30.0e-6], radius: 5.0e-6}
fluid:
  coupling_mode: one_way_frozen
  density: 1004.0
  viscosity: 1.467e-3
  inlet_velocity: 0.5
  outlet_pressure: 0.0
  spinup: {tolerance: 1.0e-7, max_steps: 20000, dt: 2.0e-7}
  grid: {nx: 16, ny: 16, nz: 48}
  solver: {algorithm: piso, correctors: 2, pressure_tolerance: 1.0e-6, pressure_rel_tolerance: 0.05,
           momentum_tolerance: 1.0e-5}
  kernel: {bandwidth: 1.0e-6, cutoff: 3.0, void_floor: 0.2}
  drag: {law: gidaspow}
dem:
  particle_diameter: 1.0e-6
  contact: {normal: hertz, damping: hertz_mindlin, tangential: none, rolling: none}
  particle_particle: {restitution: 0.5}
  particle_grain: {restitution: 0.5}
  drag_integration: exponential
  insertion: {plane_z: 4.0e-6, rate: 1.0, total: 0, start_time: 0.0, end_time: 0.0, velocity: [0.0, 0.0, 0.5]}
  threads: 1
