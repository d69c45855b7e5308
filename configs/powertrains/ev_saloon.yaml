# Reference battery-electric car: Jaguar I-PACE-like (the JLR EV closest to Salter et al.'s test cars).
name: ev_saloon
description: Jaguar I-PACE-like all-wheel-drive EV, regen first with friction fill (I-PACE blending)
drive:
  kind: electric
  torque_max: {value: 696, unit: N m, tag: verified, source: "spec car_and_powertrain.md: two motors, ~696 N m together"}
  power_max: {value: 294000, unit: W, tag: verified, source: "spec car_and_powertrain.md: two motors, ~294 kW"}
  gear_ratio: {value: 9.04, unit: "-", tag: recalled, source: "I-PACE single-speed reduction, press data"}
  wheel_radius: {value: 0.36, unit: m, tag: estimate, source: "245/50 R20 tyre, loaded radius"}
  efficiency: {value: 0.92, unit: "-", tag: estimate, source: "research 5.2: motor + inverter peak 0.92-0.94, taken near the low end as a drive-cycle mean"}
  axle_share: [0.5, 0.5]  # two equal motors, front and rear [E]
  adhesion_coefficient: {value: 1.0, unit: "-", tag: estimate, source: "research 5.1: peak mu dry 1.0"}
regen:
  torque_max: {value: 696, unit: N m, tag: estimate, source: "taken equal to the traction torque of the PM motors"}
  power_max: {value: 120000, unit: W, tag: estimate, source: "chosen so that the 0.4 g regen holds up to ~50 km/h at 2.2 t"}
  decel_max: {value: 3.92, unit: m/s^2, tag: verified, source: "spec: I-PACE regen up to ~0.4 g with the brake pedal before friction"}
  onset_time: {value: 0.75, unit: s, tag: estimate, source: "spec comfort targets: regen onset ramps 0.5-1 s"}
  fade_speed_low: {value: 1.4, unit: m/s, tag: estimate, source: "spec: regen fades to 0 below ~5-10 km/h (5 km/h)"}
  fade_speed_high: {value: 2.8, unit: m/s, tag: estimate, source: "spec: regen fades to 0 below ~5-10 km/h (10 km/h)"}
  soc_derate_start: {value: 0.9, unit: "-", tag: estimate, source: "spec: regen derated at high state of charge; linear to 0 from 0.9 to 1"}
  blending: regen_first
brakes:
  decel_max: {value: 9.0, unit: m/s^2, tag: estimate, source: "full friction braking on dry road, ~0.9 g"}
  axle_share: [0.65, 0.35]  # front-biased brake distribution [E]
battery:
  capacity_kwh: {value: 90, unit: kWh, tag: verified, source: "spec car_and_powertrain.md: 90 kWh"}
  charge_efficiency: {value: 0.97, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97; sqrt(0.94) each way"}
  discharge_efficiency: {value: 0.97, unit: "-", tag: estimate, source: "research 5.2: round trip 0.9-0.97; sqrt(0.94) each way"}
  initial_soc: {value: 0.8, unit: "-", tag: estimate, source: "typical start of a journey"}
