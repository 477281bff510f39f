# Leaning over a table with a hand on a wall: not from the paper.
# Ground, a table in front of the robot (its top at z = 0.8 m, from x = 0.45 to 1.05 m) and a wall
# on its right (the face at y = -0.55 m). The feet stay where they are; the hands come and go,
# and with both on, the CoM leans out past the toes, which only the hands make feasible.
name: lean-on-table
summary: leaning over a table with a hand on a wall, the CoM past the toes (not from the paper)
mu: 0.8
camera: [-1.6, 3.0, 1.0]
blocks:
  - name: ground
    center: [0.0, 0.0, -0.1]
    size: [8.0, 8.0, 0.2]
    surfaces: {ground: +z}
  - name: table
    center: [0.75, 0.1, 0.4]
    size: [0.6, 1.2, 0.8]
    surfaces: {table.top: +z}          # tangent x, bitangent y: at = (x - 0.75, y - 0.1)
  - name: wall
    center: [0.5, -0.75, 1.0]
    size: [3.0, 0.4, 2.0]
    surfaces: {wall.side: +y}          # tangent z, bitangent x: at = (height - 1.0, x - 0.5)
phases:
  - name: "1: standing on both feet"
    com_target: [0.02, 0.0]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
  - name: "2: right hand on the wall"
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: wall.side, at: [0.1, -0.2]}
  - name: "3: left hand on the table too, leaning out"
    duration: 1.5
    com_target: [0.13, 0.02]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: wall.side, at: [0.1, -0.2]}
      - {surface: left_hand, on: table.top, at: [-0.2, 0.15]}
  - name: "4: leaning on the table alone"
    duration: 1.5
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: left_hand, on: table.top, at: [-0.2, 0.15]}
