# Case of tsan_dem_threads (issue 11, item 4): the DEM's threaded loop under
# ThreadSanitizer. Sticky lignin spheres inserted fast into a short box and carried by a
# uniform fluid through the outlet, so that every serial event of the loop happens often:
# insertion, outlet removal (array compaction), neighbour-list rebuilds with re-ordering,
# and the cdt_relative rolling impulses of thread 0.
run:
  name: tsan_dem_threads
  end_time: 1.0e-8
  seed: 7
time:
  dt_fluid: 1.0e-8
  dt_dem: 1.0e-10
services:
  fluid: {command: [mock_fluid]}
  dem: {command: [dem_service]}
domain:
  lo: [0.0, 0.0, 0.0]
  hi: [8.0e-6, 8.0e-6, 12.0e-6]
  fluid_sides: symmetry
  particle_sides: reflecting
gravity: [0.0, 0.0, 0.0]
materials:
  particle: {name: lignin, density: 1451.0, shear_modulus: 2.0e7, poisson_ratio: 0.25}
  grain: {name: ceramic, density: 3100.0, shear_modulus: 7.0e10, poisson_ratio: 0.2}
grains:
  spheres:
    - {centre: [4.0e-6, 4.0e-6, 7.0e-6], radius: 2.0e-6}
fluid:
  density: 1004.0
  viscosity: 1.467e-3
  inlet_velocity: 0.5
  grid: {nx: 4, ny: 4, nz: 6}
dem:
  particle_diameter: 1.0e-6
  contact: {normal: jkr, damping: hertz_mindlin, tangential: mindlin, rolling: cdt_relative}
  particle_particle: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 0.6}
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, surface_energy: 1.0}
  neighbor_skin: 1.0e-7
  insertion: {plane_z: 1.0e-6, rate: 6.0e8, total: 400, start_time: 0.0, end_time: 1.0, velocity: [0.0, 0.0, 40.0]}
  threads: 2
