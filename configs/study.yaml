# The study's case (docs/case.md): 1-micron lignin particles depositing in one pore of a
# ceramic membrane. 1000 particles inserted at 5e5 per second for 2e-3 s, 2.2e-3 s in all,
# CFD step 1e-8 s, DEM step 1e-10 s (100 sub-steps per window).
# Viscosity: 1.467e-3 Pa s, the likelier value for black liquor (the study prints
# 1.467 Pa s; configs/study_printed_viscosity.yaml runs that one). This is the default.
run:
  name: study
  end_time: 2.2e-3          # s: every particle has deposited or left by then
  seed: 20240601
time:
  dt_fluid: 1.0e-8          # s, CFD step
  dt_dem: 1.0e-10           # s, DEM step (Rayleigh step of the lignin spheres: 1.3e-9 s)
coupling:
  scheme: serial            # DEM then fluid in each window; parallel overlaps them on two cores
services:
  fluid: {command: [fluid_service], endpoint: ipc}
  dem: {command: [dem_service], endpoint: ipc}
checkpoint:
  every_seconds: 1.0e-4     # of simulated time (every_windows: N counts windows instead)
  keep: 3
supervision:
  reply_timeout: 120
  startup_timeout: 30
  max_consecutive_failures: 3
output:
  diagnostics_every_seconds: 1.0e-5   # simulated time: the same record at any window
  snapshot_every_seconds: 2.0e-4
  progress_interval: 10
  picture_times: [5.0e-4, 1.0e-3, 1.5e-3, 2.2e-3]
  contact_definition: interacting  # what Q, the histogram and the pm share count: every live contact,
                                   # EDEM's notion (a JKR pair within delta_c is a contact); or touching
domain:
  lo: [0.0, 0.0, 0.0]
  hi: [20.0e-6, 20.0e-6, 60.0e-6]
  fluid_sides: symmetry     # the case's symmetry planes
  particle_sides: reflecting  # the particle-side mirror of the symmetry planes (a particle
                              # reflected at x = 0 is the image of one entering the next pore)
gravity: [0.0, 0.0, 0.0]    # micron particles in a 0.5 m/s flow: gravity is negligible
materials:
  particle: {name: lignin, density: 1451.0, shear_modulus: 2.0e7, poisson_ratio: 0.25}
  grain: {name: ceramic, density: 3100.0, shear_modulus: 7.0e10, poisson_ratio: 0.2}
grains:
  # Default arrangement: one grain of diameter 10e-6 at the centre of the cross-section,
  # half-way along the flow; with the symmetry planes its images form a square array 20e-6
  # apart with 10e-6 pores, which reproduces the study's clean-bed pressure drop.
  spheres:
    - {centre: [10.0e-6, 10.0e-6, 30.0e-6], radius: 5.0e-6}
fluid:
  density: 1004.0
  viscosity: 1.467e-3       # Pa s, likelier value (see the header)
  inlet_velocity: 0.5
  outlet_pressure: 0.0
  # The particle phase starts in the developed clean-bed flow: the fluid solves it at
  # configure (pseudo-time steps of dt until max|du|/max|u| per step < tolerance; not
  # simulated time; steps, wall time and pressure drop in the run's log).
  spinup: {tolerance: 1.0e-7, max_steps: 20000, dt: 2.0e-7}
  grid: {nx: 24, ny: 24, nz: 80}   # 46,080 cells (the study: 46,400), 0.83 x 0.83 x 0.75 um
  solver: {algorithm: piso, correctors: 2, pressure_tolerance: 1.0e-6, pressure_rel_tolerance: 0.05,
           momentum_tolerance: 1.0e-5,
           threads: 2}   # both cores for the fluid while the DEM waits (serial scheme); the same
                         # bits for any count; the sweep sets 1 to run two cases at once
  kernel: {bandwidth: 1.0e-6, cutoff: 3.0, void_floor: 0.2}   # sigma = one particle diameter
  particle_forces: pressure_and_viscous   # model A in full: -V_p grad p + V_p div tau (docs/physics.md §2)
  drag: {law: gidaspow}     # the study's choice (Ergun / Wen & Yu)
dem:
  particle_diameter: 1.0e-6
  # The study ran EDEM 2020, so the contact law is EDEM's (docs/physics.md §1): its
  # Hertz-Mindlin with JKR (one force-overlap curve both ways, attraction from the gap
  # delta_c), its standard rolling friction on the contact's net normal force
  # (M = -mu_r |F_n| R_i w_i/|w_i|), and its JKR sliding friction on the repulsive part
  # 4 E* a^3/(3 R*). The pre-issue-9 law: jkr_variant hysteretic, both loads pulloff_offset.
  contact:
    normal: jkr
    damping: hertz_mindlin
    tangential: mindlin
    rolling: cdt
    jkr_variant: edem
    rolling_load: net
    sliding_load: repulsive
  particle_particle: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 0.6}
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, surface_energy: 1.0}
  drag_integration: exponential
  insertion:
    plane_z: 4.0e-6         # just downstream of the inlet, beyond the kernel's reach (3 sigma + r)
                            # from the inlet face: a kernel that straddles it disturbs the
                            # pressure drop (README, fluid)
    rate: 5.0e5             # particles per second
    total: 1000
    start_time: 0.0
    end_time: 2.0e-3
    velocity: [0.0, 0.0, 0.5]
  threads: 1
