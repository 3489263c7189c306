# Belokonov & Kramlikh 2022, §2.4.2 (Figs 2.5, 2.6): 450 km with aerodynamic and gravity-gradient torques,
# oscillation about the balancing angle α_b = arccos(k_a/|k_g|) = 62.34° (k_a = 1.3e-6, |k_g| = 2.8e-6 1/s^2,
# given directly: the textbook lacks the aerodynamic data). From Δα0 = −2°, Δα0' = −0.01 °/s to amplitudes
# 0.5° / 0.005 °/s in 16 orbits. Run with --design; textbook k_d: 5.58e-5 1/s.
name: damp-passive-450km-16orbits
satellite: ../configs/textbook-appendix-a.yaml
orbit: {altitude_km: 450, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  aerodynamics: true
  gravity_gradient: true
  orbital_decay: false
  planar_override: {k_a_per_s2: 1.3e-6, k_g_per_s2: 2.8e-6}
initial_state: {alpha_deg: 60.336, alpha_rate_deg_s: -0.01}
control:
  mode: passive
  damping_per_s: 5.58e-5
  target: {angle_deg: 0.5, rate_deg_s: 0.005, orbits: 16}
