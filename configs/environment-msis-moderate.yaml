# NRLMSIS 2.1 at moderate solar activity, explicit space weather (never downloaded).
atmosphere: {model: nrlmsis, f107: 150, f107a: 150, ap: 15, date: "2024-03-20T12:00:00", latitude_deg: 0, longitude_deg: 0}
aerodynamics: true
gravity_gradient: true
orbital_decay: true
