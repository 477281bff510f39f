# Feet flat on the ground, both hands on the top of a wall 1.1 m high, 0.4 m in front.
name: hands on a wall top, feet on the ground
com: [0.05, 0.0, 0.85]
mass: 90.0
contacts:
  - name: left_sole
    rectangle: {center: [0.0, 0.1, 0.0], length: 0.21, width: 0.13}
    normal: [0, 0, 1]
    mu: 0.8
  - name: right_sole
    rectangle: {center: [0.0, -0.1, 0.0], length: 0.21, width: 0.13}
    normal: [0, 0, 1]
    mu: 0.8
  - name: left_hand
    rectangle: {center: [0.4, 0.25, 1.1], length: 0.06, width: 0.06}
    normal: [0, 0, 1]
    mu: 0.8
  - name: right_hand
    rectangle: {center: [0.4, -0.25, 1.1], length: 0.06, width: 0.06}
    normal: [0, 0, 1]
    mu: 0.8
