# Route file: see envs/world/route.py for units (length/radius m, curvature 1/m, speed_limit_kmh km/h,
# grade_percent %, left turns positive) and carry-over of speed/grade/surface.
name: salter_provocation
source: After the provocative test route of Salter et al. 2019 as described in spec/excitation.md (start at 40 km/h, curves, speed changes,
  unpaved section with range ≈ 87 mm, SD ≈ 7.5 mm) [R]; layout and radii are estimates [E]
description: Start at 40 km/h, left and right bends, 600 m unpaved section at 30 km/h, an S-bend, a tight hairpin-like bend
continuity: curvature
segments:
- {type: straight, length: 300.0, speed_limit_kmh: 40, surface: B}
- {type: clothoid, length: 40.0, curvature_start: 0.0, curvature_end: 0.016666666666666666}
- {type: arc, length: 56.0, radius: 60.0}
- {type: clothoid, length: 40.0, curvature_start: 0.016666666666666666, curvature_end: 0.0}
- {type: straight, length: 200.0, speed_limit_kmh: 60}
- {type: clothoid, length: 40.0, curvature_start: 0.0, curvature_end: -0.0125}
- {type: arc, length: 72.0, radius: -80.0}
- {type: clothoid, length: 40.0, curvature_start: -0.0125, curvature_end: 0.0}
- {type: straight, length: 150.0, speed_limit_kmh: 30}
- {type: straight, length: 600.0, surface: salter_unpaved}
- {type: straight, length: 150.0, speed_limit_kmh: 50, surface: B}
- {type: clothoid, length: 30.0, curvature_start: 0.0, curvature_end: 0.01}
- {type: clothoid, length: 60.0, curvature_start: 0.01, curvature_end: -0.01}
- {type: clothoid, length: 30.0, curvature_start: -0.01, curvature_end: 0.0}
- {type: straight, length: 250.0, speed_limit_kmh: 40}
- {type: clothoid, length: 30.0, curvature_start: 0.0, curvature_end: 0.02, speed_limit_kmh: 30}
- {type: arc, length: 30.0, radius: 50.0}
- {type: clothoid, length: 30.0, curvature_start: 0.02, curvature_end: 0.0}
- {type: straight, length: 300.0, speed_limit_kmh: 60}
