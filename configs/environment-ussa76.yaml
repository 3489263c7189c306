# Default environment: USSA76 density, all torques, orbital decay.
atmosphere: {model: ussa76}
aerodynamics: true
gravity_gradient: true
orbital_decay: true
