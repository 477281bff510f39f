# Written from docs/scenarios.md alone by a user who had not read the code (its third try; what
# failed before: docs/scenarios.md, "Scenes nobody tuned"). tests/test_new_scenes.py runs it.
# Step one foot across a 22 cm gap, right hand on a wall.
# Two ground blocks, top at z = 0: the near one ends at x = 0.12, the far one starts at x = 0.34.
# A wall on the right, its face at y = -0.55.
name: gap-step
summary: one foot across a 22 cm gap between two ground blocks, right hand on a wall
mu: 0.8
camera: [-1.0, 3.0, 1.0]
blocks:
  - name: near_ground
    center: [-0.94, 0.0, -0.1]
    size: [2.12, 2.0, 0.2]
    surfaces: {near: +z}               # at = (x + 0.94, y)
  - name: far_ground
    center: [1.34, 0.0, -0.1]
    size: [2.0, 2.0, 0.2]
    surfaces: {far: +z}                # at = (x - 1.34, y)
  - name: wall
    center: [0.2, -0.75, 1.0]
    size: [3.0, 0.4, 2.0]
    surfaces: {wall.side: +y}          # at = (z - 1.0, x - 0.2)
phases:
  - name: "1: standing on the near block"
    com_target: [0.0, 0.0]
    contacts:
      - {surface: left_sole, on: near, at: [0.94, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: near, at: [0.94, -0.1], heading: [1, 0, 0]}
  - name: "2: right hand on the wall"
    com_target: [0.0, -0.09]
    contacts:
      - {surface: left_sole, on: near, at: [0.94, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: near, at: [0.94, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: wall.side, at: [0.1, 0.05]}
  - name: "3: on the right foot and the wall, left foot across"
    com_target: [0.0, -0.1]
    contacts:
      - {surface: right_sole, on: near, at: [0.94, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: wall.side, at: [0.1, 0.05]}
  - name: "4: straddling the gap, hand on the wall"
    com_target: [0.08, -0.06]
    contacts:
      - {surface: left_sole, on: far, at: [-0.89, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: near, at: [0.94, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: wall.side, at: [0.1, 0.05]}
  - name: "5: straddling the gap, hand off"
    com_target: [0.2, 0.0]
    contacts:
      - {surface: left_sole, on: far, at: [-0.89, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: near, at: [0.94, -0.1], heading: [1, 0, 0]}
