# Unitree G1 (29 joints, rubber hands): g1_29dof_rev_1_0.urdf with a free-flyer root (nq 36,
# nv 35, 33.34 kg). The URDF gives its feet four 5 mm spheres as collision geometry and its hands
# none, so the feet and hands collide through their visual meshes (the stance IK's and the
# rehearsal's clearance; MuJoCo touches through the surfaces' boxes, as for every robot).
# Effort limits: 88-139 N m at the hips and knees, 35 N m at the ankles and waist, 25 N m at
# the shoulders and elbows, 5 N m at the wrists' last two joints.
name: g1
summary: Unitree G1, 29 joints, 33 kg, rubber hands
urdf: robots/g1_description/urdf/g1_29dof_rev_1_0.urdf
# Standing with the knees bent 0.4 rad (the ankle and hip taking half each, so the feet stay
# flat) and the arms slightly out and down; the base height puts the soles on z = 0.
reference:
  base: [0.0, 0.0, 0.7796]
  joints:
    left_hip_pitch_joint: -0.2
    left_knee_joint: 0.4
    left_ankle_pitch_joint: -0.2
    right_hip_pitch_joint: -0.2
    right_knee_joint: 0.4
    right_ankle_pitch_joint: -0.2
    left_shoulder_roll_joint: 0.2
    right_shoulder_roll_joint: -0.2
    left_elbow_joint: 0.6
    right_elbow_joint: 0.6
collision_from_visual: [left_ankle_roll_link, right_ankle_roll_link, left_rubber_hand, right_rubber_hand]
acceleration_limit: 60.0
surfaces:
  # the bottom face of the foot (0.208 x 0.076 m), in the ankle's last link
  - name: left_sole
    frame: left_ankle_roll_link
    links: [left_ankle_roll_link]
    normal: [0, 0, -1]
    x_axis: [1, 0, 0]
    source: bottom face of left_ankle_roll_link's mesh
  # the outer edge of the fist (the little finger's side): it faces down when the forearm points
  # forward. The rubber is rounded: the face is the 2 mm band below its lowest point, where a
  # pad pressed by tens of newtons touches (0.025 x 0.041 m)
  - name: left_hand
    frame: left_rubber_hand
    links: [left_rubber_hand]
    normal: [0, 0, -1]
    x_axis: [1, 0, 0]
    band: 0.002
    source: lowest 2 mm of left_rubber_hand's mesh
  - name: right_sole
    frame: right_ankle_roll_link
    links: [right_ankle_roll_link]
    normal: [0, 0, -1]
    x_axis: [1, 0, 0]
    source: bottom face of right_ankle_roll_link's mesh
  - name: right_hand
    frame: right_rubber_hand
    links: [right_rubber_hand]
    normal: [0, 0, -1]
    x_axis: [1, 0, 0]
    band: 0.002
    source: lowest 2 mm of right_rubber_hand's mesh
