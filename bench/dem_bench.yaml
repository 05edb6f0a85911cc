# Case for dem_bench (issue 3, item 8), the same bed as the reference LIGGGHTS deck
# (reference-bench/dem/in.dep): 1000 spheres d = 1 um, density 1451, E = 5e7 Pa
# (G = 2e7, nu = 0.25), restitution 0.1, sliding friction 2.0, rolling friction 1.2 (cdt),
# JKR with gamma 0.6 between particles and 1.0 with the plane wall z = 0 (E = 1.68e11,
# nu = 0.2: G = 7e10), box 20 x 20 um periodic in x and y, gravity 1e6 m/s^2 along -z,
# dt = 1e-10 s. The particles are placed by the bench itself (random, seeded, like the
# deck's init.data: z in [4, 58] um, centres at least 1.3 um apart).
run:
  name: dem_bench
  end_time: 1.0e-8
  seed: 12345
time:
  dt_fluid: 1.0e-8
  dt_dem: 1.0e-10
services:
  fluid: {command: [mock_fluid]}
  dem: {command: [dem_service]}
domain:
  lo: [0.0, 0.0, -2.0e-6]      # the wall plane at z = 0 holds the bed, not the box face
  hi: [20.0e-6, 20.0e-6, 62.0e-6]
  fluid_sides: periodic
  particle_sides: periodic
gravity: [0.0, 0.0, -1.0e6]
materials:
  particle: {name: lignin, density: 1451.0, shear_modulus: 2.0e7, poisson_ratio: 0.25}
  grain: {name: ceramic, density: 3100.0, shear_modulus: 7.0e10, poisson_ratio: 0.2}
  wall: {name: ceramic, density: 3100.0, shear_modulus: 7.0e10, poisson_ratio: 0.2}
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
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 1.0}
  particle_wall: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 1.0}
  walls_z: [0.0]
  neighbor_skin: 1.0e-7        # as the deck
  fluid_forces: false
  insertion: {plane_z: 1.0e-5, rate: 1.0, total: 0, end_time: 0.0, velocity: [0.0, 0.0, 0.0]}
