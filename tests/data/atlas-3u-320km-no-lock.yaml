# A weakly stable 3U (centre of mass 0.5 cm ahead of the geometric centre) released at alpha = 40 deg, 320 km,
# spin 1.0-2.4 deg/s: alpha max rises smoothly with the spin, no cell locks to a ratio and the late alpha
# amplitude stays at the early one. None of these cells is resonant; growth against the first period alone
# called most of them resonant.
name: atlas-3u-320km-no-lock
satellite:
  name: 3U-weak
  mass_kg: 4.0
  length_m: 0.34
  reference_area_m2: 0.01
  side_area_ratio: 3.4
  drag_coefficient: 2.2
  inertia_kg_m2: {xx: 0.0067, yy: 0.041, zz: 0.041, xy: 0.0, xz: 0.0, yz: 0.0}
  com_offset_m: {x: 0.005, y: 0.0, z: 0.0}
orbit: {altitude_km: 320, inclination_deg: 51.6}
environment:
  atmosphere: {model: ussa76}
  orbital_decay: false
initial_state:
  alpha_deg: 40
  psi_deg: 0
  phi_deg: 0
  rates_deg_s: {x: 1.0, y: 0.0, z: 0.0}
  rates_frame: trajectory
requirements:
  spin_deg_s: [0.5, 3.0]
  altitude_km: [300, 340]
  precession: both
  margin_pct: 10
atlas:
  altitude_km: [320, 320, 10]
  spin_deg_s: [1.0, 2.4, 0.2]
  duration_s: 30000
