# configs/study.yaml with the viscosity as printed in the study, 1.467 Pa s (the likelier
# value, 1.467e-3 Pa s, is study.yaml's). The particle relaxation time rho_p d^2 / (18 mu) is
# then 5.5e-11 s, below the DEM step: the drag is integrated exactly in the DEM and
# semi-implicitly in the fluid (docs/physics.md §2). Everything else is study.yaml's.
base: study.yaml
run:
  name: study_printed_viscosity
fluid:
  viscosity: 1.467          # Pa s, as printed in the study
