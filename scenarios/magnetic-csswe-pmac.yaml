# CSSWE's passive magnetic attitude control (Gerhardt & Palo 2010): a 3U with a 0.29 A·m² bar magnet across its
# long axis and two pairs of HyMu-80 hysteresis rods (95 mm x 1 mm, the apparent loop of a rod that long) on the two
# axes perpendicular to the magnet, released tumbling at (10, 5, 5) °/s in a 600 km, 55° orbit. The paper's
# simulation settles within 10° of the field lines after 6.5 days; this model takes 13.5
# (docs/validation.md#passive-magnetic-settling-csswe). The inputs are those of a public re-implementation of the
# paper (see the docs); the mass, the centre-of-mass offset and the aerodynamic data are placeholders: at 600 km
# the aerodynamic and gravity-gradient torques are below 1e-7 N·m against the magnet's ~1e-5 N·m.
name: magnetic-csswe-pmac
satellite:
  name: CSSWE
  mass_kg: 3.0
  length_m: 0.34
  reference_area_m2: 0.01
  side_area_ratio: 3.4
  drag_coefficient: 2.2
  inertia_kg_m2: {xx: 0.00551, yy: 0.02552, zz: 0.02565, xy: 0.0, xz: 0.0, yz: 0.0}
  com_offset_m: {x: 0.001, y: 0.0, z: 0.0}
  magnetic:
    magnet: {dipole_Am2: 0.29, axis: z}
    rods:   # the apparent loop of Gerhardt & Palo (H_c 12 A/m, B_r 0.004 T, B_s 0.025 T): no further demagnetisation
      - {axis: x, length_m: 0.095, diameter_m: 0.001, demagnetizing_factor: 0, count: 2,
         loop: {coercivity_A_m: 12.0, remanence_T: 0.004, saturation_T: 0.025}}
      - {axis: y, length_m: 0.095, diameter_m: 0.001, demagnetizing_factor: 0, count: 2,
         loop: {coercivity_A_m: 12.0, remanence_T: 0.004, saturation_T: 0.025}}
orbit: {altitude_km: 600, inclination_deg: 55}
epoch: "2010-06-01T00:00:00Z"
environment:
  atmosphere: {model: ussa76}
  magnetic_field: {model: igrf}
initial_state:
  alpha_deg: 0
  psi_deg: 0
  phi_deg: 0
  rates_deg_s: {x: 10.0, y: 5.0, z: 5.0}
simulation: {duration_s: 1382400, output_step_s: 60}   # 16 days
