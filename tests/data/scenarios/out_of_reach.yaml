# A test fixture: the second phase asks the CoM 1.5 m ahead of the feet, beyond what the legs
# reach: mcwcm check and mcwcm scenario must refuse it in one line naming the phase.
name: out-of-reach
mu: 0.8
blocks:
  - name: ground
    center: [0.0, 0.0, -0.1]
    size: [4.0, 4.0, 0.2]
    surfaces: {ground: +z}
phases:
  - name: "1: standing"
    com_target: [0.02, 0.0]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
  - name: "2: far past the toes"
    com_target: [1.5, 0.0]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
  - name: "3: standing again"
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
