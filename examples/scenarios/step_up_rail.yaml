# Written from docs/scenarios.md alone by a user who had not read the code (its third try; what
# failed before: docs/scenarios.md, "Scenes nobody tuned"). tests/test_new_scenes.py runs it.
# Step up onto a 15 cm platform while holding a side rail with the right hand.
# Ground; a platform in front (top at z = 0.15, front edge at x = 0.22); a rail on the right
# (top at z = 1.0 m, at y = -0.47 m, 8 cm wide).
name: step-up
summary: stepping onto a 15 cm platform, right hand on a side rail
mu: 0.8
camera: [-1.5, -3.0, 1.2]
blocks:
  - name: ground
    center: [0.0, 0.0, -0.1]
    size: [8.0, 8.0, 0.2]
    surfaces: {ground: +z}
  - name: platform
    center: [0.52, 0.0, 0.075]
    size: [0.6, 1.2, 0.15]
    surfaces: {platform.top: +z}       # at = (x - 0.52, y)
  - name: rail
    center: [0.3, -0.47, 0.97]
    size: [1.6, 0.08, 0.06]
    surfaces: {rail.top: +z}           # at = (x - 0.3, y + 0.47)
phases:
  - name: "1: standing on both feet"
    limit_margin: 0.03
    com_target: [0.0, 0.0]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
  - name: "2: right hand on the rail"
    limit_margin: 0.03
    com_target: [0.0, -0.05]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.15, 0.0]}
  - name: "3: on the right foot and the rail, left foot swinging"
    limit_margin: 0.03
    com_target: [0.0, -0.1]
    contacts:
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.15, 0.0]}
  - name: "4: left foot on the platform"
    limit_margin: 0.03
    com_target: [0.30, 0.07]
    contacts:
      - {surface: left_sole, on: platform.top, at: [-0.16, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.15, 0.0]}
  - name: "5: on the left foot and the rail, right foot swinging"
    limit_margin: 0.03
    com_target: [0.36, 0.1]
    contacts:
      - {surface: left_sole, on: platform.top, at: [-0.16, 0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.15, 0.0]}
  - name: "6: both feet on the platform"
    limit_margin: 0.03
    com_target: [0.36, 0.0]
    contacts:
      - {surface: left_sole, on: platform.top, at: [-0.16, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: platform.top, at: [-0.16, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.15, 0.0]}
