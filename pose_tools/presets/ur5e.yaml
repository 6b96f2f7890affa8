# ur5e: Universal Robots UR5e, standard DH, from the DH base frame to tool0.
#
# Source (DH table): Universal Robots, "DH Parameters for calculations of kinematics and
# dynamics" (support article, universal-robots.com), UR5e row:
#   d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 [m],
#   alpha = [pi/2, 0, 0, pi/2, -pi/2, 0], theta offsets 0.
# Source (limits): UniversalRobots/Universal_Robots_ROS2_Description,
# config/ur5e/joint_limits.yaml: +-2 pi for every joint except elbow_joint, +-pi.
# Joint names: the same repository's ur_macro.xacro (without a tf_prefix).
#
# Frames: the DH base frame is ur_description's base_link_inertia (and the controller's
# "base"), which is base_link turned by pi about z; the last DH frame is tool0. To report
# poses in base_link, set base_transform to [0, 0, 0, 0, 0, 1, 0] (pi about z).
# Home pose (q = 0): tool0 at (-0.8172, -0.2329, 0.0628).
description: 'Universal Robots UR5e (standard DH), DH base frame to tool0'
dh_convention: standard
joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint,
              wrist_2_joint, wrist_3_joint]
joint_types: [revolute, revolute, revolute, revolute, revolute, revolute]
a: [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0]
alpha: [1.5707963267948966, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
d: [0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996]
theta: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
base_transform: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
tool_transform: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
lower_limits: [-6.283185307179586, -6.283185307179586, -3.141592653589793,
               -6.283185307179586, -6.283185307179586, -6.283185307179586]
upper_limits: [6.283185307179586, 6.283185307179586, 3.141592653589793,
               6.283185307179586, 6.283185307179586, 6.283185307179586]
