# climbing between two parallel walls 1 m apart (the paper's scenario 1): the built-in scenario 'chimney' written as a scenario file
# (mcwcm scenario examples/scenarios/chimney.yaml); tests/test_scenario_file.py keeps the two equal.
name: chimney-file
summary: climbing between two parallel walls 1 m apart (the paper's scenario 1)
mu: 0.8
camera: [-3.2, 0.0, 0.4]
blocks:
- name: left_wall
  center: [0.0, 0.65, 1.5]
  size: [2.0, 0.3, 3.0]
  surfaces: {left_wall: -y}
- name: right_wall
  center: [0.0, -0.65, 1.5]
  size: [2.0, 0.3, 3.0]
  surfaces: {right_wall: +y}
phases:
- name: '1: feet edges only'
  contacts:
  - surface: left_sole_front
    'on': left_wall
    at: [0.0, -0.5]
  - surface: right_sole_front
    'on': right_wall
    at: [-0.5, 0.0]
- name: '2: feet edges and hands'
  contacts:
  - surface: left_sole_front
    'on': left_wall
    at: [0.0, -0.5]
  - surface: right_sole_front
    'on': right_wall
    at: [-0.5, 0.0]
  - surface: left_hand
    'on': left_wall
    at: [0.0, 0.4]
  - surface: right_hand
    'on': right_wall
    at: [0.4, 0.0]
- name: '3: hands only'
  posture: {leg_left_4_joint: 2.0, leg_right_4_joint: 2.0}
  contacts:
  - surface: left_hand
    'on': left_wall
    at: [0.0, 0.4]
  - surface: right_hand
    'on': right_wall
    at: [0.4, 0.0]
