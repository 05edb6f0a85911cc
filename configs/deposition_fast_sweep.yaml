# The mu_r response of the fast one-way deposition case (configs/deposition_fast.yaml):
# mu_r_pp in {0.1, 0.6, 1.2, 1.8, 2.4, 3.0} x mu_r_pm in {0.1, 3.0}, 12 runs.
#   orchestrator sweep configs/deposition_fast_sweep.yaml --out runs/deposition_fast_sweep --jobs 2
# Resumable: rerun the same command after an interruption. One-way (frozen clean-bed
# field): the deposit does not act on the flow, so the pressure drop column is the clean
# bed's; the calibration report is indicative only (the study's calibration is the coupled
# configs/study_sweep.yaml).
sweep:
  name: deposition_fast_sweep
  base: deposition_fast.yaml       # relative to this file
  mu_r_pp: [0.1, 0.6, 1.2, 1.8, 2.4, 3.0]
  mu_r_pm: [0.1, 3.0]
  overrides: {}                    # dotted keys applied to every case, e.g. {run.end_time: 6.0e-5}
  calibration:
    porosity: porosity_eq17        # porosity_eq17 | porosity_yang | porosity_geometric
    coordination: including_grains # including_grains | particles_only
    band: [0.61, 0.71]
    min_coordination: 2.13
