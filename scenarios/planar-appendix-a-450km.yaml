# Belokonov & Kramlikh 2022, §2.3 and appendix A: planar motion at 450 km under aerodynamic and
# gravity-gradient torques. The textbook gives |k_g| = 2.8e-6 1/s^2 and k_a = 1.3e-6 1/s^2 but not all
# the aerodynamic data behind k_a, so both are given directly (environment.planar_override).
# Textbook: balancing angle α_b ≈ 63° (cos α_b = k_a/|k_g| gives 62.3°); initial point Δα0 = −2°,
# Δα0' = −0.01 °/s from it (Fig. 2.2).
name: planar-appendix-a-450km
satellite: ../configs/textbook-appendix-a.yaml
orbit: {altitude_km: 450, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  aerodynamics: true
  gravity_gradient: true
  orbital_decay: false
  planar_override: {k_a_per_s2: 1.3e-6, k_g_per_s2: 2.8e-6}
initial_state: {alpha_deg: 60.336, alpha_rate_deg_s: -0.01}
