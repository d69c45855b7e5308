# Battery-electric intercity coach for the regen-scheduling scenario (spec: bus powertrain).
name: ev_coach
description: battery-electric two-axle coach, rear-axle drive, regen share commanded per vehicle
drive:
  kind: electric
  torque_max: {value: 2800, unit: N m, tag: estimate, source: "central e-motor of a 12 m electric coach"}
  power_max: {value: 300000, unit: W, tag: estimate, source: "spec bus powertrain: power limit ~300 kW"}
  gear_ratio: {value: 5.0, unit: "-", tag: estimate, source: "rear-axle reduction"}
  wheel_radius: {value: 0.52, unit: m, tag: estimate, source: "295/80 R22.5 tyre, loaded radius"}
  efficiency: {value: 0.93, unit: "-", tag: estimate, source: "research 5.2: motor + inverter 0.92-0.94"}
  axle_share: [0.0, 1.0]
  adhesion_coefficient: {value: 0.8, unit: "-", tag: estimate, source: "truck tyres on dry asphalt"}
regen:
  torque_max: {value: 2800, unit: N m, tag: estimate, source: "taken equal to the traction torque"}
  power_max: {value: 250000, unit: W, tag: estimate, source: "below the 300 kW traction limit (battery charge power)"}
  decel_max: {value: 1.5, unit: m/s^2, tag: estimate, source: "spec comfort targets: longitudinal deceleration <= 1.5-2 m/s^2"}
  onset_time: {value: 1.0, unit: s, tag: estimate, source: "spec comfort targets: regen onset ramps 0.5-1 s"}
  fade_speed_low: {value: 1.4, unit: m/s, tag: estimate, source: "spec: fade below ~5-10 km/h"}
  fade_speed_high: {value: 2.8, unit: m/s, tag: estimate, source: "spec: fade below ~5-10 km/h"}
  soc_derate_start: {value: 0.9, unit: "-", tag: estimate, source: "linear derate to 0 from SoC 0.9 to 1"}
  blending: commanded
brakes:
  decel_max: {value: 3.5, unit: m/s^2, tag: estimate, source: "spec bus powertrain: service braking ~3-4 m/s^2"}
  axle_share: [0.55, 0.45]
battery:
  capacity_kwh: {value: 450, unit: kWh, tag: estimate, source: "12 m battery-electric coach"}
  charge_efficiency: {value: 0.97, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97"}
  discharge_efficiency: {value: 0.97, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97"}
  initial_soc: {value: 0.8, unit: "-", tag: estimate, source: "typical start of a journey"}
