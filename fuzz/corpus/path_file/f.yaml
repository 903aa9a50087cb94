header:
  stamp:
    sec: 0
    nanosec: 0
  frame_id: map
poses:
- header:
    frame_id: map
  pose:
    position:
      x: 2.0
      y: 2.0
      z: 0.0
- header:
    frame_id: map
  pose:
    position:
      x: 38.0
      y: 28.0
      z: 0.0
---
