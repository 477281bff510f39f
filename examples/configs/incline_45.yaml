# Left sole on flat ground, right sole on a 45-degree incline that rises along +x.
name: one foot on a 45 degree incline
com: [0.08, 0.0, 0.9]
mass: 90.0
contacts:
  - name: left_sole
    rectangle: {center: [0.0, 0.1, 0.0], length: 0.21, width: 0.13}
    normal: [0, 0, 1]
    mu: 0.8
  - name: right_sole
    rectangle: {center: [0.25, -0.1, 0.2], length: 0.21, width: 0.13}
    # columns: up the slope, across the slope, normal (-sin 45, 0, cos 45)
    rotation:
      - [0.7071067811865476, 0.0, -0.7071067811865476]
      - [0.0, 1.0, 0.0]
      - [0.7071067811865476, 0.0, 0.7071067811865476]
    mu: 0.8
