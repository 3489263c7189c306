# Belokonov & Kramlikh 2022, §2.4.1 (Figs 2.3, 2.4): high orbit (no aerodynamic torque), oscillation about
# the local vertical α = 90° with |k_g| = 2.8e-6 1/s^2 (the textbook's value; appendix A gives 2.84e-6).
# From Δα0 = −2°, Δα0' = −0.01 °/s to amplitudes 0.5° / 0.005 °/s in 16 orbits of the 450 km orbit
# (the textbook's T = 89702 s). Run with --design; the textbook prints
# k_d = 5.58e-5 (16 orbits) and 1.8916e-4 1/s (8 orbits) for the 450 km case (§2.4.2).
name: damp-passive-high-16orbits
satellite: ../configs/textbook-appendix-a.yaml
orbit: {altitude_km: 450, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  aerodynamics: false
  gravity_gradient: true
  orbital_decay: false
  planar_override: {k_g_per_s2: 2.8e-6}
initial_state: {alpha_deg: 88.0, alpha_rate_deg_s: -0.01}
control:
  mode: passive
  target: {angle_deg: 0.5, rate_deg_s: 0.005, orbits: 16}
