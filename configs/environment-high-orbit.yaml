# High orbit: no aerodynamic torque, gravity gradient only, no decay (Belokonov & Kramlikh 2022, §2.1).
atmosphere: {model: ussa76}
aerodynamics: false
gravity_gradient: true
orbital_decay: false
