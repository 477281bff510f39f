# A test fixture: standing on both feet, then the CoM asked almost over the toes. Every stance is
# reachable, but the second's static margin is a fraction of a percent of the weight: legal, and
# on the edge of what the soles support (mcwcm check and mcwcm scenario must flag it).
name: on-the-edge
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
  - name: "2: over the toes"
    com_target: [0.09, 0.0]
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
