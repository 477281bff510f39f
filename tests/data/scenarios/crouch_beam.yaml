# Written from docs/scenarios.md alone by a user who had not read the code (its third try; what
# failed before: docs/scenarios.md, "Scenes nobody tuned"). tests/test_new_scenes.py runs it.
# Crouch under a low beam, left hand on a table in front.
# Ground; a table in front (top at z = 0.55 m, from x = 0.40 to 1.10 m); a beam across the
# robot's way in front of its head (x = 0.20 to 0.36 m, underside at z = 1.20 m).
name: crouch-beam
summary: crouching and leaning under a low beam, left hand on a table
mu: 0.8
camera: [-1.0, 3.0, 1.2]
blocks:
  - name: ground
    center: [0.0, 0.0, -0.1]
    size: [8.0, 8.0, 0.2]
    surfaces: {ground: +z}
  - name: table
    center: [0.75, 0.15, 0.275]
    size: [0.7, 1.0, 0.55]
    surfaces: {table.top: +z}          # at = (x - 0.75, y - 0.15)
  - name: beam
    center: [0.28, 0.0, 1.27]
    size: [0.16, 2.0, 0.14]
    surfaces: {}
phases:
  - name: "1: standing on both feet"
    com_target: [0.0, 0.0]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
  - name: "2: crouching"
    com_target: [0.02, 0.0, 0.72]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
  - name: "3: left hand on the table"
    com_target: [0.06, 0.03, 0.70]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: left_hand, on: table.top, at: [-0.27, 0.05]}
  - name: "4: deeper, leaning on the hand under the beam"
    com_target: [0.12, 0.05, 0.61]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: left_hand, on: table.top, at: [-0.27, 0.05]}
  - name: "5: hand off, still crouched"
    com_target: [0.02, 0.0, 0.70]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
