header:
  stamp:
    sec: 0
    nanosec: 0
  frame_id: map
poses:
- header:
    stamp:
      sec: 0
      nanosec: 0
    frame_id: map
  pose:
    position:
      x: 1.5
      y: 1.0
      z: 0.0
    orientation:
      x: 0.0
      y: 0.0
      z: 0.44302928369872063
      w: 0.8965071409561658
- header:
    stamp:
      sec: 0
      nanosec: 0
    frame_id: map
  pose:
    position:
      x: 2.8
      y: 2.7
      z: 0.0
    orientation:
      x: 0.0
      y: 0.0
      z: 0.44302928369872063
      w: 0.8965071409561658
- header:
    stamp:
      sec: 0
      nanosec: 0
    frame_id: map
  pose:
    position:
      x: 2.8
      y: 2.7
      z: 0.0
    orientation:
      x: 0.0
      y: 0.0
      z: 0.229752920547361
      w: 0.9732489894677302
- header:
    stamp:
      sec: 0
      nanosec: 0
    frame_id: map
  pose:
    position:
      x: 3.4000000000000004
      y: 3.0
      z: 0.0
    orientation:
      x: 0.0
      y: 0.0
      z: 0.229752920547361
      w: 0.9732489894677302
- header:
    stamp:
      sec: 0
      nanosec: 0
    frame_id: map
  pose:
    position:
      x: 3.4000000000000004
      y: 3.0
      z: 0.0
    orientation:
      x: 0.0
      y: 0.0
      z: 2.220446049250313e-16
      w: 1.0
- header:
    stamp:
      sec: 0
      nanosec: 0
    frame_id: map
  pose:
    position:
      x: 8.5
      y: 3.0
      z: 0.0
    orientation:
      x: 0.0
      y: 0.0
      z: 2.220446049250313e-16
      w: 1.0
---
