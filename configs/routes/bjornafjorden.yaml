# Route file: see envs/world/route.py for units (length/radius m, curvature 1/m, speed_limit_kmh km/h,
# grade_percent %, left turns positive) and carry-over of speed/grade/surface.
name: bjornafjorden
source: 'Bridge: simplified research model of the Bjørnafjorden floating bridge (R = 5000 m, arc 5000 m) [V], shared/research/vehicle_bridge_params.md
  §1.1; approaches, spirals, speed limits and grades are estimates [E]'
description: 'E39 Os-Tysnes crossing: 1.5 km approach, 250 m spiral, 5 km curved floating bridge (left-hand), spiral, 1.5 km exit'
continuity: curvature
segments:
- {type: straight, length: 1500.0, speed_limit_kmh: 80, grade_percent: -1.5, surface: B}
- {type: clothoid, length: 250.0, curvature_start: 0.0, curvature_end: 0.0002, grade_percent: 0.0}
- type: arc
  length: {value: 5000.0, unit: m, tag: verified, source: 'costabm/floating_bridge_inhomogeneous_skew_winds: simple_5km_bridge_geometry.py
      (arc length)'}
  radius: {value: 5000.0, unit: m, tag: verified, source: same file (plan radius R = 5000 m)}
  surface: A
  bridge: bjornafjorden
- {type: clothoid, length: 250.0, curvature_start: 0.0002, curvature_end: 0.0, surface: B}
- {type: straight, length: 1500.0, grade_percent: 1.5}
