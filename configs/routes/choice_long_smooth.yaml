# Route file: see envs/world/route.py for units (length/radius m, curvature 1/m, speed_limit_kmh km/h,
# grade_percent %, left turns positive) and carry-over of speed/grade/surface.
name: choice_long_smooth
source: Synthetic route-choice set between the same two end points (0, 0) and (3000, 0) m [E]
description: 'Long smooth detour: gentle bends (R = 600 m), class A, 90 km/h'
continuity: curvature
segments:
- {type: straight, length: 30.0, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: 0.0, curvature_end: 0.0016666666666666668, speed_limit_kmh: 90, surface: A}
- {type: arc, length: 460.0, radius: 600.0, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: 0.0016666666666666668, curvature_end: 0.0, speed_limit_kmh: 90, surface: A}
- {type: straight, length: 300.0, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: 0.0, curvature_end: -0.0016666666666666668, speed_limit_kmh: 90, surface: A}
- {type: arc, length: 460.0, radius: -600.0, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: -0.0016666666666666668, curvature_end: 0.0, speed_limit_kmh: 90, surface: A}
- {type: straight, length: 426.238, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: 0.0, curvature_end: -0.0016666666666666668, speed_limit_kmh: 90, surface: A}
- {type: arc, length: 460.0, radius: -600.0, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: -0.0016666666666666668, curvature_end: 0.0, speed_limit_kmh: 90, surface: A}
- {type: straight, length: 300.0, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: 0.0, curvature_end: 0.0016666666666666668, speed_limit_kmh: 90, surface: A}
- {type: arc, length: 460.0, radius: 600.0, speed_limit_kmh: 90, surface: A}
- {type: clothoid, length: 80.0, curvature_start: 0.0016666666666666668, curvature_end: 0.0, speed_limit_kmh: 90, surface: A}
- {type: straight, length: 30.0, speed_limit_kmh: 90, surface: A}
