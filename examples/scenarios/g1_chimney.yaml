# The paper's chimney (scenario 1) sized for the Unitree G1: walls 0.8 m apart (Talos's are 1.0 m),
# the soles flat on the walls (G1 has no toe edge to push with: its toe is rounded to 2 cm) and
# the rubber fists' outer edges pressing the walls 0.6 m above them.
name: g1-chimney
summary: G1 climbing between two walls 0.8 m apart, soles and fists on the walls
robot: g1
mu: 0.8
camera: [-3.2, 0.0, 0.4]
blocks:
  - name: left_wall
    center: [0.0, 0.55, 1.2]
    size: [2.0, 0.3, 2.4]
    surfaces: {left_wall: -y}          # inner face at y = 0.4; at = (x, z - 1.2)
  - name: right_wall
    center: [0.0, -0.55, 1.2]
    size: [2.0, 0.3, 2.4]
    surfaces: {right_wall: +y}         # inner face at y = -0.4; at = (z - 1.2, x)
phases:
  - name: "1: soles only"
    limit_margin: 0.03
    contacts:
      - {surface: left_sole, on: left_wall, at: [0.0, -0.4]}
      - {surface: right_sole, on: right_wall, at: [-0.4, 0.0]}
  - name: "2: soles and fists"
    limit_margin: 0.03
    contacts:
      - {surface: left_sole, on: left_wall, at: [0.0, -0.4]}
      - {surface: right_sole, on: right_wall, at: [-0.4, 0.0]}
      - {surface: left_hand, on: left_wall, at: [0.0, 0.2]}
      - {surface: right_hand, on: right_wall, at: [0.2, 0.0]}
  - name: "3: fists only"
    limit_margin: 0.03
    posture: {left_knee_joint: 2.0, right_knee_joint: 2.0}
    contacts:
      - {surface: left_hand, on: left_wall, at: [0.0, 0.2]}
      - {surface: right_hand, on: right_wall, at: [0.2, 0.0]}
