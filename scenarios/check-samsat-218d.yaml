# CI design check: SamSat-218D deployed with a spin of 0.5–3 °/s, mission 200–400 km.
# `cubesat-res check scenarios/check-samsat-218d.yaml` exits 1: the shape ratios' critical
# curves cross that band (the paper's Figs 11–12).
name: check-samsat-218d
satellite: ../configs/samsat-218d.yaml
requirements:
  spin_deg_s: [0.5, 3.0]
  altitude_km: [200, 400]
  precession: both
  margin_pct: 10
