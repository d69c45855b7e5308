# A generic small 6-DOF hexapod (Stewart platform) for car and bus drives, with a classical washout tuned to it.
# All values are estimates: typical of compact electric hexapods (stroke ≈ 0.4-0.5 m actuators), not one product.
# Angles in rad (the degrees are in each source note). The washout form is Reid & Nahon (1985), UTIAS Report 296;
# its corner frequencies here are chosen so a 1 m/s² sustained step fits the ±0.25 m surge/sway excursion.
name: generic_hexapod
description: "Generic compact hexapod: ±0.25 m surge/sway, ±0.2 m heave, ±20° roll/pitch, ±25° yaw, 3 °/s tilt rate"
limits:
  surge:
    excursion: {value: 0.25, unit: m, tag: estimate, source: "generic compact hexapod"}
    velocity: {value: 0.5, unit: m/s, tag: estimate, source: "generic compact hexapod"}
    acceleration: {value: 6.0, unit: m/s^2, tag: estimate, source: "generic compact hexapod (≈ 0.6 g)"}
  sway:
    excursion: {value: 0.25, unit: m, tag: estimate, source: "generic compact hexapod"}
    velocity: {value: 0.5, unit: m/s, tag: estimate, source: "generic compact hexapod"}
    acceleration: {value: 6.0, unit: m/s^2, tag: estimate, source: "generic compact hexapod (≈ 0.6 g)"}
  heave:
    excursion: {value: 0.2, unit: m, tag: estimate, source: "generic compact hexapod"}
    velocity: {value: 0.4, unit: m/s, tag: estimate, source: "generic compact hexapod"}
    acceleration: {value: 6.0, unit: m/s^2, tag: estimate, source: "generic compact hexapod (≈ 0.6 g)"}
  roll:
    excursion: {value: 0.3490658504, unit: rad, tag: estimate, source: "generic compact hexapod (20°)"}
    velocity: {value: 0.5235987756, unit: rad/s, tag: estimate, source: "generic compact hexapod (30 °/s)"}
    acceleration: {value: 5.2359877560, unit: rad/s^2, tag: estimate, source: "generic compact hexapod (300 °/s²)"}
  pitch:
    excursion: {value: 0.3490658504, unit: rad, tag: estimate, source: "generic compact hexapod (20°)"}
    velocity: {value: 0.5235987756, unit: rad/s, tag: estimate, source: "generic compact hexapod (30 °/s)"}
    acceleration: {value: 5.2359877560, unit: rad/s^2, tag: estimate, source: "generic compact hexapod (300 °/s²)"}
  yaw:
    excursion: {value: 0.4363323130, unit: rad, tag: estimate, source: "generic compact hexapod (25°)"}
    velocity: {value: 0.5235987756, unit: rad/s, tag: estimate, source: "generic compact hexapod (30 °/s)"}
    acceleration: {value: 5.2359877560, unit: rad/s^2, tag: estimate, source: "generic compact hexapod (300 °/s²)"}
  tilt_rate: {value: 0.0523598776, unit: rad/s, tag: estimate, source: "3 °/s, below the semicircular-canal threshold (Reid & Nahon 1985 §3.2)"}
washout:
  surge:
    scale: {value: 0.6, unit: "-", tag: estimate, source: "chosen for this workspace"}
    natural_frequency: {value: 2.0, unit: rad/s, tag: estimate, source: "chosen for this workspace (Reid & Nahon 1985 form)"}
    damping: {value: 1.0, unit: "-", tag: estimate, source: "critical damping, as in Reid & Nahon 1985"}
    break_frequency: {value: 0.5, unit: rad/s, tag: estimate, source: "chosen for this workspace"}
  sway:
    scale: {value: 0.6, unit: "-", tag: estimate, source: "chosen for this workspace"}
    natural_frequency: {value: 2.0, unit: rad/s, tag: estimate, source: "chosen for this workspace (Reid & Nahon 1985 form)"}
    damping: {value: 1.0, unit: "-", tag: estimate, source: "critical damping, as in Reid & Nahon 1985"}
    break_frequency: {value: 0.5, unit: rad/s, tag: estimate, source: "chosen for this workspace"}
  heave:
    scale: {value: 0.6, unit: "-", tag: estimate, source: "chosen for this workspace"}
    natural_frequency: {value: 3.0, unit: rad/s, tag: estimate, source: "chosen for this workspace (Reid & Nahon 1985 form)"}
    damping: {value: 1.0, unit: "-", tag: estimate, source: "critical damping, as in Reid & Nahon 1985"}
    break_frequency: {value: 0.5, unit: rad/s, tag: estimate, source: "chosen for this workspace"}
  roll:
    scale: {value: 0.7, unit: "-", tag: estimate, source: "chosen for this workspace"}
    natural_frequency: {value: 1.0, unit: rad/s, tag: estimate, source: "chosen for this workspace (Reid & Nahon 1985 form)"}
    damping: {value: 1.0, unit: "-", tag: estimate, source: "critical damping, as in Reid & Nahon 1985"}
  pitch:
    scale: {value: 0.7, unit: "-", tag: estimate, source: "chosen for this workspace"}
    natural_frequency: {value: 1.0, unit: rad/s, tag: estimate, source: "chosen for this workspace (Reid & Nahon 1985 form)"}
    damping: {value: 1.0, unit: "-", tag: estimate, source: "critical damping, as in Reid & Nahon 1985"}
  yaw:
    scale: {value: 0.7, unit: "-", tag: estimate, source: "chosen for this workspace"}
    natural_frequency: {value: 1.0, unit: rad/s, tag: estimate, source: "chosen for this workspace (Reid & Nahon 1985 form)"}
    damping: {value: 1.0, unit: "-", tag: estimate, source: "critical damping, as in Reid & Nahon 1985"}
  tilt:
    natural_frequency: {value: 2.0, unit: rad/s, tag: estimate, source: "chosen for this workspace"}
    damping: {value: 1.0, unit: "-", tag: estimate, source: "critical damping, as in Reid & Nahon 1985"}
