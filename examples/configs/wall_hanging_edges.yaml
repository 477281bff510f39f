# Hanging from the top of a wall (top at 1.5 m, face at x = 0.45): hands on the top, and only
# the front edges of the soles pressed against the vertical face (2 corner points each).
name: hanging, feet edges on the wall face
com: [0.15, 0.0, 1.0]
mass: 90.0
contacts:
  - {name: left_toe_left,   position: [0.45,  0.165, 0.5], normal: [-1, 0, 0], mu: 0.8}
  - {name: left_toe_right,  position: [0.45,  0.035, 0.5], normal: [-1, 0, 0], mu: 0.8}
  - {name: right_toe_left,  position: [0.45, -0.035, 0.5], normal: [-1, 0, 0], mu: 0.8}
  - {name: right_toe_right, position: [0.45, -0.165, 0.5], normal: [-1, 0, 0], mu: 0.8}
  - name: left_hand
    rectangle: {center: [0.5, 0.25, 1.5], length: 0.06, width: 0.06}
    normal: [0, 0, 1]
    mu: 0.8
  - name: right_hand
    rectangle: {center: [0.5, -0.25, 1.5], length: 0.06, width: 0.06}
    normal: [0, 0, 1]
    mu: 0.8
