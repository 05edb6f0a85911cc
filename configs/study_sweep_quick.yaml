# The coupled study at reduced size (issue 9, item 6): the study's mu_r grid cut to
# mu_r_pp in {0.1, 0.6, 1.2, 1.8, 2.4, 3.0} x mu_r_pm in {0.1, 3.0}, 12 coupled runs of
# configs/study_quick.yaml (its physics, materials, EDEM contact law and 16x16x48 fluid
# grid, two-way coupled), with the insertion aimed at the grain so that every case
# deposits more than 100 particles: 400 particles at 2e6 per second on the inlet plane
# inside the grain's shadow (an 8 um square in front of the 10 um grain; the inserted
# stream is 3.3 % solids, dilute enough that the particles arrive one by one, see
# configs/deposition_fast.yaml), 3.2e-4 s simulated (the last particle passes the grain by
# about 2.6e-4 s). About 40 minutes here with --jobs 2.
#   orchestrator sweep configs/study_sweep_quick.yaml --out runs/study_sweep_quick --jobs 2
# Resumable: rerun the same command after an interruption. The deposit is small (a few
# hundred particles, one grain): read the table as the trend of the full study_sweep, not
# as its calibration.
sweep:
  name: study_sweep_quick
  base: study_quick.yaml           # relative to this file
  mu_r_pp: [0.1, 0.6, 1.2, 1.8, 2.4, 3.0]
  mu_r_pm: [0.1, 3.0]
  overrides:
    run.end_time: 3.2e-4
    dem.insertion.total: 400
    dem.insertion.rate: 2.0e6
    dem.insertion.end_time: 2.0e-4
    dem.insertion.margin: 6.0e-6
    output.snapshot_every_windows: 4000
    output.picture_times: [1.6e-4, 3.2e-4]
    checkpoint.every_windows: 8000
  calibration:
    porosity: porosity_eq17        # porosity_eq17 | porosity_yang | porosity_geometric
    coordination: including_grains # including_grains | particles_only
    band: [0.61, 0.71]
    min_coordination: 2.13
