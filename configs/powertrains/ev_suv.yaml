# Battery-electric SUV of Range Rover Velar size (estimates scaled from the I-PACE).
name: ev_suv
description: large all-wheel-drive electric SUV, regen first with friction fill
drive:
  kind: electric
  torque_max: {value: 800, unit: N m, tag: estimate, source: "I-PACE figure scaled to a ~2.5 t SUV"}
  power_max: {value: 300000, unit: W, tag: estimate, source: "I-PACE class twin-motor drive"}
  gear_ratio: {value: 9.0, unit: "-", tag: estimate, source: "single-speed EV reduction"}
  wheel_radius: {value: 0.38, unit: m, tag: estimate, source: "255/50 R21 tyre, loaded radius"}
  efficiency: {value: 0.92, unit: "-", tag: estimate, source: "research 5.2: motor + inverter 0.92-0.94"}
  axle_share: [0.5, 0.5]
  adhesion_coefficient: {value: 1.0, unit: "-", tag: estimate, source: "research 5.1: peak mu dry 1.0"}
regen:
  torque_max: {value: 800, unit: N m, tag: estimate, source: "taken equal to the traction torque"}
  power_max: {value: 130000, unit: W, tag: estimate, source: "I-PACE estimate scaled by mass"}
  decel_max: {value: 3.92, unit: m/s^2, tag: estimate, source: "blended regen maximum of production BEVs 0.3-0.4 g (research 5.2)"}
  onset_time: {value: 0.75, unit: s, tag: estimate, source: "spec comfort targets: regen onset ramps 0.5-1 s"}
  fade_speed_low: {value: 1.4, unit: m/s, tag: estimate, source: "spec: fade below ~5-10 km/h"}
  fade_speed_high: {value: 2.8, unit: m/s, tag: estimate, source: "spec: fade below ~5-10 km/h"}
  soc_derate_start: {value: 0.9, unit: "-", tag: estimate, source: "linear derate to 0 from SoC 0.9 to 1"}
  blending: regen_first
brakes:
  decel_max: {value: 9.0, unit: m/s^2, tag: estimate, source: "full friction braking on dry road"}
  axle_share: [0.65, 0.35]
battery:
  capacity_kwh: {value: 100, unit: kWh, tag: estimate, source: "large-SUV battery"}
  charge_efficiency: {value: 0.97, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97"}
  discharge_efficiency: {value: 0.97, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97"}
  initial_soc: {value: 0.8, unit: "-", tag: estimate, source: "typical start of a journey"}
