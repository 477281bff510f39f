# Stepping onto a 15 cm platform while holding a side rail with the right hand: a scene not shipped,
# for the replay page's browser test (tests/test_playback.py). Ground; a platform in front and to
# the left (its top at z = 0.15 m); on the right a rail, a solid balustrade 0.9 m high whose top the
# hand holds. No `camera` key: the page chooses its view. From the usual side view (-y, the
# robot's right) the balustrade stands between the eye and the legs.
name: platform-rail
summary: stepping onto a 15 cm platform holding a side rail with the right hand (a test scene)
mu: 0.8
blocks:
  - name: ground
    center: [0.0, 0.0, -0.1]
    size: [8.0, 8.0, 0.2]
    surfaces: {ground: +z}
  - name: platform
    center: [0.45, 0.15, 0.075]
    size: [0.5, 0.6, 0.15]
    surfaces: {platform.top: +z}       # tangent x, bitangent y: at = (x - 0.45, y - 0.15)
  - name: rail
    center: [0.3, -0.5, 0.45]
    size: [1.6, 0.1, 0.9]
    surfaces: {rail.top: +z}           # tangent x, bitangent y: at = (x - 0.3, y + 0.5)
phases:
  - name: "1: both feet on the ground, right hand on the rail"
    contacts:
      - {surface: left_sole, on: ground, at: [0.0, 0.1], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0]}
  - name: "2: left foot lifted"
    contacts:
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0]}
  - name: "3: left foot on the platform"
    contacts:
      - {surface: left_sole, on: platform.top, at: [-0.15, -0.05], heading: [1, 0, 0]}
      - {surface: right_sole, on: ground, at: [0.0, -0.1], heading: [1, 0, 0]}
      - {surface: right_hand, on: rail.top, at: [-0.1, 0.0]}
