# Talos (PAL Robotics): talos_reduced.urdf with a free-flyer root (nq 39, nv 38, 90.27 kg) and the
# SRDF's half-sitting posture. Its surfaces are measured from its collision meshes (in metres:
# soles 0.1951 x 0.1174, 0.4 mm below the sole frame; hands 0.032 x 0.073 and 0.050 x 0.100).
name: talos
summary: PAL Robotics' Talos (reduced model), 32 joints, 90 kg, grippers
urdf: robots/talos_data/robots/talos_reduced.urdf
reference:
  srdf: robots/talos_data/srdf/talos.srdf
  configuration: half_sitting
acceleration_limit: 60.0
surfaces:
  # the bottom face of the foot's collision mesh, as the rectangle in the sole frame
  - name: left_sole
    frame: left_sole_link
    links: [leg_left_6_link]
    normal: [0, 0, -1]
    x_axis: [1, 0, 0]
    source: bottom face of leg_left_6_link's collision mesh
  # the foot's front-bottom edge: where its mesh touches a wall that its sole meets at 45° (toe
  # up). The toe is rounded, so this edge lies ahead of the bottom face's front edge.
  - name: left_sole_front
    frame: left_sole_link
    links: [leg_left_6_link]
    normal: [1, 0, -1]
    x_axis: [0, 1, 0]
    shape: edge
    source: front-bottom edge of leg_left_6_link's collision mesh (its support along (1, 0, -1)/sqrt 2)
  # the back of the gripper (fingers and motors included): it points backwards in half-sitting,
  # hence downwards when the arm reaches forward
  - name: left_hand
    frame: gripper_left_base_link
    links: [gripper_left_*]
    normal: [-1, 0, 0]
    x_axis: [0, 0, 1]
    source: -x face of the left hand's collision meshes
  - name: right_sole
    frame: right_sole_link
    links: [leg_right_6_link]
    normal: [0, 0, -1]
    x_axis: [1, 0, 0]
    source: bottom face of leg_right_6_link's collision mesh
  - name: right_sole_front
    frame: right_sole_link
    links: [leg_right_6_link]
    normal: [1, 0, -1]
    x_axis: [0, 1, 0]
    shape: edge
    source: front-bottom edge of leg_right_6_link's collision mesh (its support along (1, 0, -1)/sqrt 2)
  # the right gripper's frame is the left's turned half a turn about z: its back is +x
  - name: right_hand
    frame: gripper_right_base_link
    links: [gripper_right_*]
    normal: [1, 0, 0]
    x_axis: [0, 0, 1]
    source: +x face of the right hand's collision meshes
