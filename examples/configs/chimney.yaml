# Wedged between two vertical walls 1.2 m apart (y = +-0.6), no ground: the front edges of both
# soles and both hands press against the walls. Any CoM acceleration is feasible (the paper's
# first case).
name: chimney, feet edges and hands on two walls
com: [0.0, 0.0, 0.9]
mass: 90.0
contacts:
  - {name: left_toe_front,  position: [ 0.105, 0.6, 0.3], normal: [0, -1, 0], mu: 0.8}
  - {name: left_toe_back,   position: [-0.025, 0.6, 0.3], normal: [0, -1, 0], mu: 0.8}
  - {name: right_toe_front, position: [ 0.105, -0.6, 0.3], normal: [0, 1, 0], mu: 0.8}
  - {name: right_toe_back,  position: [-0.025, -0.6, 0.3], normal: [0, 1, 0], mu: 0.8}
  - name: left_hand
    rectangle: {center: [0.0, 0.6, 1.3], length: 0.06, width: 0.06}
    rotation: [[1, 0, 0], [0, 0, -1], [0, 1, 0]]
    mu: 0.8
  - name: right_hand
    rectangle: {center: [0.0, -0.6, 1.3], length: 0.06, width: 0.06}
    rotation: [[1, 0, 0], [0, 0, 1], [0, -1, 0]]
    mu: 0.8
