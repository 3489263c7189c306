# The disturbance-free double integrator α'' = u/J_n (Belokonov & Kramlikh 2022, eq. (3.17)):
# the appendix-B manoeuvre with the aerodynamic and gravity-gradient terms switched off.
# Here the minimum-energy program equals the cubic and the bang-bang reaches the target exactly.
# Run: cubesat-res reorient scenarios/reorient-double-integrator.yaml --method all
name: reorient-double-integrator
satellite: ../configs/textbook-appendix-b.yaml
orbit: {altitude_km: 415.0, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  aerodynamics: false
  gravity_gradient: false
  orbital_decay: false
control:
  mode: reorient
  max_torque_Nm: 5.0e-6
  from: {alpha_deg: 180, rate_deg_s: 2}
  to:   {alpha_deg: 0, rate_deg_s: 0}
  duration_s: 1400
  target_turns: as_written  # the book goes to exactly 0° (360° would be reached first: 158 s, not 434 s)
