# Route file: see envs/world/route.py for units (length/radius m, curvature 1/m, speed_limit_kmh km/h,
# grade_percent %, left turns positive) and carry-over of speed/grade/surface.
name: choice_rough_shortcut
source: Synthetic route-choice set between the same two end points (0, 0) and (3000, 0) m [E]
description: Straight shortcut with a 1 km rough class-E track at 40 km/h
continuity: curvature
segments:
- {type: straight, length: 1000.0, speed_limit_kmh: 70, surface: B}
- {type: straight, length: 1000.0, speed_limit_kmh: 40, surface: E}
- {type: straight, length: 1000.0, speed_limit_kmh: 70, surface: B}
