# Route file: see envs/world/route.py for units (length/radius m, curvature 1/m, speed_limit_kmh km/h,
# grade_percent %, left turns positive) and carry-over of speed/grade/surface.
name: choice_short_curvy
source: Synthetic route-choice set between the same two end points (0, 0) and (3000, 0) m [E]
description: 'Curvy country road: four S-bends (R = 120-150 m), classes B and C, 50-60 km/h'
continuity: curvature
segments:
- {type: straight, length: 100.0, speed_limit_kmh: 60, surface: B}
- {type: clothoid, length: 40.0, curvature_start: 0.0, curvature_end: 0.006666666666666667, speed_limit_kmh: 60, surface: B}
- {type: arc, length: 110.0, radius: 150.0, speed_limit_kmh: 60, surface: B}
- {type: clothoid, length: 40.0, curvature_start: 0.006666666666666667, curvature_end: 0.0, speed_limit_kmh: 60, surface: B}
- {type: straight, length: 150.0, speed_limit_kmh: 60, surface: B}
- {type: clothoid, length: 40.0, curvature_start: 0.0, curvature_end: -0.006666666666666667, speed_limit_kmh: 60, surface: B}
- {type: arc, length: 110.0, radius: -150.0, speed_limit_kmh: 60, surface: B}
- {type: clothoid, length: 40.0, curvature_start: -0.006666666666666667, curvature_end: 0.0, speed_limit_kmh: 60, surface: B}
- {type: straight, length: 100.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: 0.0, curvature_end: -0.008333333333333333, speed_limit_kmh: 50, surface: C}
- {type: arc, length: 66.0, radius: -120.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: -0.008333333333333333, curvature_end: 0.0, speed_limit_kmh: 50, surface: C}
- {type: straight, length: 100.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: 0.0, curvature_end: 0.008333333333333333, speed_limit_kmh: 50, surface: C}
- {type: arc, length: 66.0, radius: 120.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: 0.008333333333333333, curvature_end: 0.0, speed_limit_kmh: 50, surface: C}
- {type: straight, length: 1222.063, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: 0.0, curvature_end: 0.008333333333333333, speed_limit_kmh: 50, surface: C}
- {type: arc, length: 66.0, radius: 120.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: 0.008333333333333333, curvature_end: 0.0, speed_limit_kmh: 50, surface: C}
- {type: straight, length: 100.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: 0.0, curvature_end: -0.008333333333333333, speed_limit_kmh: 50, surface: C}
- {type: arc, length: 66.0, radius: -120.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 30.0, curvature_start: -0.008333333333333333, curvature_end: 0.0, speed_limit_kmh: 50, surface: C}
- {type: straight, length: 100.0, speed_limit_kmh: 50, surface: C}
- {type: clothoid, length: 40.0, curvature_start: 0.0, curvature_end: -0.006666666666666667, speed_limit_kmh: 60, surface: B}
- {type: arc, length: 110.0, radius: -150.0, speed_limit_kmh: 60, surface: B}
- {type: clothoid, length: 40.0, curvature_start: -0.006666666666666667, curvature_end: 0.0, speed_limit_kmh: 60, surface: B}
- {type: straight, length: 150.0, speed_limit_kmh: 60, surface: B}
- {type: clothoid, length: 40.0, curvature_start: 0.0, curvature_end: 0.006666666666666667, speed_limit_kmh: 60, surface: B}
- {type: arc, length: 110.0, radius: 150.0, speed_limit_kmh: 60, surface: B}
- {type: clothoid, length: 40.0, curvature_start: 0.006666666666666667, curvature_end: 0.0, speed_limit_kmh: 60, surface: B}
- {type: straight, length: 100.0, speed_limit_kmh: 60, surface: B}
