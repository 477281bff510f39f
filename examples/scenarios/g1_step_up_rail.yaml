# The step onto a platform (step_up_rail.yaml) sized for the Unitree G1: a 10 cm platform, the
# rail at 0.7 m, feet 0.24 m apart (G1's hips are 0.24 m apart, Talos's 0.17 m).
name: g1-step-up
summary: G1 stepping onto a 10 cm platform, right hand on a side rail
robot: g1
mu: 0.8
blocks:
  - name: ground
    center: [0.0, 0.0, -0.1]
    size: [8.0, 8.0, 0.2]
    surfaces: {ground: +z}
  - name: platform
    center: [0.4, 0.0, 0.05]
    size: [0.5, 1.0, 0.1]
    surfaces: {platform.top: +z}       # at = (x - 0.4, y); front edge at x = 0.15
  - name: rail
    center: [0.25, -0.36, 0.68]
    size: [1.4, 0.06, 0.04]
    surfaces: {rail.top: +z}           # at = (x - 0.25, y + 0.36)
phases:
  - name: "1: standing on both feet"
    limit_margin: 0.03
    com_target: [0.0, 0.0]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.12], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.12], heading: [1, 0, 0]}
  - name: "2: right hand on the rail"
    limit_margin: 0.03
    com_target: [0.0, -0.09]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.12], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.12], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0], heading: [1, 0, 0]}
  - name: "3: on the right foot and the rail, left foot swinging"
    limit_margin: 0.03
    com_target: [0.02, -0.11]
    contacts:
      - {surface: right_sole, on: ground, at: [0.0, -0.12], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0], heading: [1, 0, 0]}
  - name: "4: left foot on the platform"
    limit_margin: 0.03
    com_target: [0.2, 0.04]
    contacts:
      - {surface: left_sole, on: platform.top, at: [-0.14, 0.12], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.12], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0], heading: [1, 0, 0]}
  - name: "5: on the left foot and the rail, right foot swinging"
    limit_margin: 0.03
    com_target: [0.26, 0.08]
    contacts:
      - {surface: left_sole, on: platform.top, at: [-0.14, 0.12], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0], heading: [1, 0, 0]}
  - name: "6: both feet on the platform"
    limit_margin: 0.03
    com_target: [0.26, 0.0]
    contacts:
      - {surface: left_sole, on: platform.top, at: [-0.14, 0.12], heading: [1, 0, 0]}
      - {surface: right_sole, on: platform.top, at: [-0.14, -0.12], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0], heading: [1, 0, 0]}
