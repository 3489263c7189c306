# Fixed-altitude variant (orbital_decay: false) of Barinova et al. 2021, Fig. 7, with ω_x = 0.5 °/s instead of 0.35:
# away from the 3/4 critical rate (0.353 °/s by eq. (29) at 312.5 km), so no resonance must be flagged.
name: fig07-reverse-3-4-fixed-0p5
satellite: ../configs/samsat-218d.yaml
orbit: {altitude_km: 312.5, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  aerodynamics: true
  gravity_gradient: true
  orbital_decay: false
initial_state:
  alpha_deg: 30
  psi_deg: 0
  phi_deg: 0
  rates_deg_s: {x: 0.5, y: 0.0, z: 0.0}
  rates_frame: trajectory
simulation: {duration_s: 40000, output_step_s: 5}
