# Belokonov & Kramlikh 2022, §3.2 (Figs 3.3–3.4): relay stabilisation on a high orbit (no aerodynamic torque),
# u = −M sign(k_α (α − α_k) + k_α' (α' − α'_k)) (T 3.6), to the local vertical α_k = 90°.
# M_max is omitted: the default is twice the peak gravity-gradient torque 3 ω0² (J_n − J_x)/2 (T §3.2).
# The closed-form arcs of (T 3.9) (linearised about the vertical) are compared in summary.json.
name: damp-relay
satellite: ../configs/textbook-appendix-a.yaml
orbit: {altitude_km: 450, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  aerodynamics: false
  gravity_gradient: true
  orbital_decay: false
  planar_override: {k_g_per_s2: 2.8e-6}
initial_state: {alpha_deg: 60.0, alpha_rate_deg_s: 0.05}
control:
  mode: relay
  gains: {angle: 1.0, rate: 100.0}
  target: {alpha_deg: 90, rate_deg_s: 0, tolerance_deg: 0.5, tolerance_deg_s: 0.005}
simulation: {duration_s: 6000, output_step_s: 2}
