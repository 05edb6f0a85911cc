# The study's calibration grid (docs/case.md): mu_r_pp in {0.1, 0.6, 1.2, 1.8, 2.4, 3.0}
# crossed with mu_r_pm in {0.1, 1.0, 2.0, 3.0}, 24 coupled runs of configs/study.yaml.
#   orchestrator sweep configs/study_sweep.yaml --out runs/study_sweep --jobs 2
# Resumable: rerun the same command after an interruption. The calibration report names
# the mu_r_pp range whose deposit porosity lies in the experimental band while the mean
# coordination number stays above the floor (the study's: 0.61-0.71 and 2.13).
sweep:
  name: study_sweep
  base: study.yaml                 # relative to this file
  mu_r_pp: [0.1, 0.6, 1.2, 1.8, 2.4, 3.0]
  mu_r_pm: [0.1, 1.0, 2.0, 3.0]
  # Dotted keys applied to every case, e.g. {run.end_time: 1.0e-3}. Two cases at a time on a
  # 2-core machine (--jobs 2), one core each: the fluid on one thread (the results are the
  # same bits for any thread count). Measured 2026-12-17: two one-thread cases at once take
  # 20.5-21.3 s per 1000 windows each, one two-thread case 10.5 s: the same throughput, so
  # --jobs 1 without this override is as fast (about 16 h for the 24 cases either way).
  overrides: {fluid.solver.threads: 1}
  calibration:
    porosity: porosity_eq17        # porosity_eq17 | porosity_yang | porosity_geometric
    coordination: including_grains # including_grains | particles_only
    band: [0.61, 0.71]
    min_coordination: 2.13
