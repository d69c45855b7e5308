# Diesel intercity coach: traction power limit, service brakes, no regeneration (spec: bus powertrain).
name: diesel_coach
description: diesel two-axle coach, rear-axle drive, friction brakes only
drive:
  kind: diesel
  torque_max: {value: 2000, unit: N m, tag: estimate, source: "12.8 l coach diesel"}
  power_max: {value: 300000, unit: W, tag: estimate, source: "spec bus powertrain: power limit ~300 kW"}
  gear_ratio: {value: 8.0, unit: "-", tag: estimate, source: "one effective gear (gearbox x axle) standing for the low gears"}
  wheel_radius: {value: 0.52, unit: m, tag: estimate, source: "295/80 R22.5 tyre, loaded radius"}
  efficiency: {value: 0.38, unit: "-", tag: estimate, source: "mean brake thermal efficiency of a heavy diesel (peak ~0.45)"}
  axle_share: [0.0, 1.0]
  adhesion_coefficient: {value: 0.8, unit: "-", tag: estimate, source: "truck tyres on dry asphalt"}
brakes:
  decel_max: {value: 3.5, unit: m/s^2, tag: estimate, source: "spec bus powertrain: service braking ~3-4 m/s^2"}
  axle_share: [0.55, 0.45]
