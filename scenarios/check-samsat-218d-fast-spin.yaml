# A design that passes: SamSat-218D spun at 12–15 °/s, flying 300–400 km. Every excitable
# (shape) critical curve stays more than 10 % below the band.
name: check-samsat-218d-fast-spin
satellite: ../configs/samsat-218d.yaml
requirements:
  spin_deg_s: [12.0, 15.0]
  altitude_km: [300, 400]
  margin_pct: 10
