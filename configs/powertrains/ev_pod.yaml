# Small automated urban pod: one rear motor; regen share commanded by the controller (the RL action).
name: ev_pod
description: small rear-drive urban EV pod, regen share commanded per vehicle
drive:
  kind: electric
  torque_max: {value: 200, unit: N m, tag: estimate, source: "small single-motor city EV"}
  power_max: {value: 50000, unit: W, tag: estimate, source: "small single-motor city EV"}
  gear_ratio: {value: 8.0, unit: "-", tag: estimate, source: "single-speed EV reduction"}
  wheel_radius: {value: 0.30, unit: m, tag: estimate, source: "175/65 R15 tyre, loaded radius"}
  efficiency: {value: 0.90, unit: "-", tag: estimate, source: "small motor, below the 0.92-0.94 peak of research 5.2"}
  axle_share: [0.0, 1.0]
  adhesion_coefficient: {value: 1.0, unit: "-", tag: estimate, source: "research 5.1: peak mu dry 1.0"}
regen:
  torque_max: {value: 200, unit: N m, tag: estimate, source: "taken equal to the traction torque"}
  power_max: {value: 30000, unit: W, tag: estimate, source: "small motor and battery"}
  decel_max: {value: 1.96, unit: m/s^2, tag: estimate, source: "rear-axle regen kept <= 0.2 g for stability (research 5.2 iii)"}
  onset_time: {value: 1.0, unit: s, tag: estimate, source: "spec comfort targets: regen onset ramps 0.5-1 s"}
  fade_speed_low: {value: 1.4, unit: m/s, tag: estimate, source: "spec: fade below ~5-10 km/h"}
  fade_speed_high: {value: 2.8, unit: m/s, tag: estimate, source: "spec: fade below ~5-10 km/h"}
  soc_derate_start: {value: 0.9, unit: "-", tag: estimate, source: "linear derate to 0 from SoC 0.9 to 1"}
  blending: commanded
brakes:
  decel_max: {value: 8.0, unit: m/s^2, tag: estimate, source: "friction braking of a small car"}
  axle_share: [0.7, 0.3]
battery:
  capacity_kwh: {value: 30, unit: kWh, tag: estimate, source: "urban pod battery"}
  charge_efficiency: {value: 0.96, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97"}
  discharge_efficiency: {value: 0.96, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97"}
  initial_soc: {value: 0.8, unit: "-", tag: estimate, source: "typical start of a journey"}
