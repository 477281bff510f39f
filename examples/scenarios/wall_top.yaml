# moving sideways while hanging from a wall top (the paper's Table I): the built-in scenario 'wall-top' written as a scenario file
# (mcwcm scenario examples/scenarios/wall_top.yaml); tests/test_scenario_file.py keeps the two equal.
name: wall-top-file
summary: moving sideways while hanging from a wall top (the paper's Table I)
mu: 0.8
camera: [-1.2, -3.2, 0.9]
blocks:
- name: ground
  center: [0.0, 0.0, -0.1]
  size: [8.0, 8.0, 0.2]
  surfaces: {ground: +z}
- name: wall
  center: [0.75, 0.0, 0.6]
  size: [0.4, 6.0, 1.2]
  surfaces: {wall.front: -x, wall.top: +z}
- name: incline
  center: [0.55, 0.0, -0.0]
  size: [0.424264068712, 6.0, 0.424264068712]
  rotate:
    axis: [0, 1, 0]
    degrees: -45.0
  surfaces: {incline: +z}
phases:
- name: '1: right foot inclined, left foot ground'
  limit_margin: 0.03
  com_target: [0.25, -0.04]
  contacts:
  - surface: right_sole
    'on': incline
    at: [0.0, -0.12]
    heading: [1.0, 0.0, 0.0]
  - surface: left_sole
    'on': ground
    at: [0.1, 0.1]
    heading: [1.0, 0.0, 0.0]
- name: '2: right foot inclined, both hands top'
  limit_margin: 0.03
  contacts:
  - surface: right_sole
    'on': incline
    at: [0.0, -0.12]
    heading: [1.0, 0.0, 0.0]
  - surface: left_hand
    'on': wall.top
    at: [-0.17, 0.25]
  - surface: right_hand
    'on': wall.top
    at: [-0.17, -0.25]
- name: '3: right foot inclined, left foot vertical, right hand top'
  limit_margin: 0.03
  contacts:
  - surface: right_sole
    'on': incline
    at: [0.0, -0.12]
    heading: [1.0, 0.0, 0.0]
  - surface: left_sole_front
    'on': wall.front
    at: [-0.15, 0.2]
    heading: [0.0, 1.0, 0.0]
  - surface: right_hand
    'on': wall.top
    at: [-0.17, -0.25]
- name: '4: left foot vertical, both hands top'
  limit_margin: 0.03
  contacts:
  - surface: left_sole_front
    'on': wall.front
    at: [-0.15, 0.2]
    heading: [0.0, 1.0, 0.0]
  - surface: left_hand
    'on': wall.top
    at: [-0.17, 0.4]
  - surface: right_hand
    'on': wall.top
    at: [-0.17, -0.25]
- name: '5: right foot inclined, both hands top'
  limit_margin: 0.03
  contacts:
  - surface: right_sole
    'on': incline
    at: [0.0, 0.0]
    heading: [1.0, 0.0, 0.0]
  - surface: left_hand
    'on': wall.top
    at: [-0.17, 0.4]
  - surface: right_hand
    'on': wall.top
    at: [-0.17, -0.25]
- name: '6: left foot ground, both hands top'
  limit_margin: 0.03
  contacts:
  - surface: left_sole
    'on': ground
    at: [0.1, 0.2]
    heading: [1.0, 0.0, 0.0]
  - surface: left_hand
    'on': wall.top
    at: [-0.17, 0.4]
  - surface: right_hand
    'on': wall.top
    at: [-0.17, -0.25]
