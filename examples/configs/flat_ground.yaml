# Standing on flat ground: both soles (0.21 m x 0.13 m, about Talos' size) flat, 0.2 m apart.
name: flat ground
com: [0.0, 0.0, 0.87]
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
