# Fast deposition case for exploring the deposit's response to rolling friction (issue 9,
# item 5): study_quick's geometry, materials, time steps and fluid grid, but ONE-WAY: the
# fluid service solves the clean-bed flow once at start-up (fluid.coupling_mode
# one_way_frozen: spin-up until the field is steady, pseudo-time, not simulated time; the
# spin-up's steps and wall time are in the log) and the DEM then runs in that frozen field
# (the fluid only samples it at the particles each window: no particle feedback on the flow,
# no fluid step). 300 particles inserted at the inlet plane at 2e6 per second inside the
# grain's shadow, 2.8e-4 s simulated (the last one passes the grain by about 2.1e-4 s and
# leaves by about 2.7e-4 s).
# The insertion must stay dilute: the solids fraction of the inserted stream is
# rate * V_p / (A * u), 3.3 % here (A = 8 x 8 um, u = 0.5 m/s); at 2e7 per second (33 %) the
# particles touch in flight and reach the grain as one agglomerate, whose packing, not the
# rolling law, sets the coordination number (the study's own stream: 0.13 %).
# For mu_r scans: configs/deposition_fast_sweep.yaml. The coupled study at reduced size:
# configs/study_quick.yaml, and its mu_r sweep configs/study_sweep_quick.yaml.
#   orchestrator run configs/deposition_fast.yaml --out runs/deposition_fast
# Why one-way rather than a prescribed-flow mock: the particles see the real clean-bed
# field of the grain (stagnation point, throat acceleration, wake) from the same solver as
# the coupled runs, so only the feedback of the deposit on the flow is left out.
run:
  name: deposition_fast
  end_time: 2.8e-4          # s
  seed: 20240601
time:
  dt_fluid: 1.0e-8          # s, window (the frozen field is sampled once per window)
  dt_dem: 1.0e-10           # s, DEM step (Rayleigh step of the lignin spheres: 1.3e-9 s)
coupling:
  scheme: serial
services:
  fluid: {command: [fluid_service], endpoint: ipc}
  dem: {command: [dem_service], endpoint: ipc}
checkpoint:
  every_windows: off        # a one-minute run: no checkpoints
  keep: 3
supervision:
  reply_timeout: 120
  startup_timeout: 60       # includes the fluid's spin-up at configure
  max_consecutive_failures: 3
output:
  diagnostics_every_windows: 100
  snapshot_every_windows: 4000
  progress_interval: 5
  picture_times: [1.2e-4, 2.8e-4]
  # What counts as a contact in Q, the histogram and the pm share: interacting (every live
  # contact, EDEM's notion: with EDEM's JKR a pair within delta_c is a contact) or touching
  # (overlap >= 0). Deposited follows the live contact network either way.
  contact_definition: interacting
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
    - {centre: [10.0e-6, 10.0e-6, 30.0e-6], radius: 5.0e-6}   # the default grain
fluid:
  density: 1004.0
  viscosity: 1.467e-3       # Pa s, likelier value (configs/study_quick.yaml header)
  inlet_velocity: 0.5
  outlet_pressure: 0.0
  coupling_mode: one_way_frozen
  spinup:
    tolerance: 1.0e-7       # steady when max|u^{n+1} - u^n| / max|u| over one spin-up step < this
    max_steps: 20000        # limit (a warning in the log if reached)
    dt: 2.0e-7              # spin-up pseudo-time step (throat Courant ~0.3); not simulated time
  grid: {nx: 16, ny: 16, nz: 48}   # study_quick's grid, 1.25 um cells
  solver: {algorithm: piso, correctors: 2, pressure_tolerance: 1.0e-6, pressure_rel_tolerance: 0.05,
           momentum_tolerance: 1.0e-5}
  kernel: {bandwidth: 1.0e-6, cutoff: 3.0, void_floor: 0.2}
  drag: {law: gidaspow}     # the study's choice (Ergun / Wen & Yu); eps = 1 in the clean bed
dem:
  particle_diameter: 1.0e-6
  # The study's contact law (study materials: JKR + hertz_mindlin + mindlin + cdt).
  contact: {normal: jkr, damping: hertz_mindlin, tangential: mindlin, rolling: cdt}
  particle_particle: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.2, surface_energy: 0.6}
  particle_grain: {restitution: 0.1, sliding_friction: 2.0, rolling_friction: 1.0, surface_energy: 1.0}
  drag_integration: exponential
  insertion:
    plane_z: 1.0e-6         # the inlet plane
    margin: 6.0e-6          # inside the grain's shadow (8 um square in front of the 10 um grain)
    rate: 2.0e6             # particles per second (inserted stream: 3.3 % solids, see the header)
    total: 300
    start_time: 0.0
    end_time: 1.5e-4
    velocity: [0.0, 0.0, 0.5]
  threads: 1
