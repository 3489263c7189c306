# A statically unstable 3U: the centre of mass 2 cm aft of the geometric centre (Δx < 0), so there
# is no aerodynamic restoring torque, no ω_a and no critical rate. Every `check` method must FAIL it.
name: check-3u-aft
satellite:
  name: 3U-aft
  mass_kg: 4.0
  length_m: 0.34
  reference_area_m2: 0.01
  side_area_ratio: 3.4
  drag_coefficient: 2.2
  inertia_kg_m2: {xx: 0.0067, yy: 0.041, zz: 0.041, xy: 0.0, xz: 0.0, yz: 0.0}
  com_offset_m: {x: -0.02, y: 0.0, z: 0.0}
orbit: {altitude_km: 320, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  orbital_decay: false
initial_state:
  alpha_deg: 10
  psi_deg: 0
  phi_deg: 0
  rates_deg_s: {x: 1.0, y: 0.0, z: 0.0}
  rates_frame: trajectory
simulation: {duration_s: 2000, output_step_s: 5}
requirements:
  spin_deg_s: [0.5, 3.0]
  altitude_km: [300, 340]
  precession: both
  margin_pct: 10
  max_violation_probability: 0.01
monte_carlo: {samples: 4, seed: 1, alpha_limit_deg: 90, duration_s: 500}
dispersions:
  initial_state.alpha_deg: {uniform: [0, 20]}
atlas:
  altitude_km: [320, 330, 10]
  spin_deg_s: [0.5, 1.0, 0.5]
  duration_s: 2000
