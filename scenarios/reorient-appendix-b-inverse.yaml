# Belokonov & Kramlikh 2022, §3.3–3.4 and appendix B (docs/model.md#planar-model, reorientation):
# 415 km, from α = 180°, α' = 2 °/s to α = 0, α' = 0, T = 1400 s, u_max = 5e-6 N m.
# Run: cubesat-res reorient scenarios/reorient-appendix-b-inverse.yaml --method inverse
name: reorient-appendix-b-inverse
satellite: ../configs/textbook-appendix-b.yaml
orbit: {altitude_km: 415.0, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  aerodynamics: true
  gravity_gradient: true
  orbital_decay: false
control:
  mode: reorient
  max_torque_Nm: 5.0e-6
  from: {alpha_deg: 180, rate_deg_s: 2}
  to:   {alpha_deg: 0, rate_deg_s: 0}
  duration_s: 1400          # inverse and min-energy; time-optimal finds its own
  target_turns: as_written  # the book goes to exactly 0° (360° would be reached first: 158 s, not 434 s)
