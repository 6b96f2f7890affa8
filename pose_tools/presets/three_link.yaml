# three_link: the textbook anthropomorphic three-link arm (standard DH), the default preset.
#
# Source: B. Siciliano et al., "Robotics: Modelling, Planning and Control", section 2.9.2,
# the anthropomorphic arm without the spherical wrist (link 2 a = l2, link 3 a = l3; the
# project's source notes had l1 and l2 there, corrected in their errata):
#   link 1: a = 0,  alpha = pi/2, d = l1, theta = q1
#   link 2: a = l2, alpha = 0,    d = 0,  theta = q2
#   link 3: a = l3, alpha = 0,    d = 0,  theta = q3
# The lengths are parameters; this preset chooses l1 = 0.5 m, l2 = 0.4 m, l3 = 0.3 m.
# Closed form: x = cos q1 (l2 cos q2 + l3 cos(q2 + q3)), y = sin q1 (...),
# z = l1 + l2 sin q2 + l3 sin(q2 + q3). No joint limits (empty lists = unlimited).
# Angles in radians (1.5707963267948966 = pi/2), lengths in metres.
description: 'Three-link anthropomorphic arm (standard DH), l1 = 0.5 m, l2 = 0.4 m, l3 = 0.3 m'
dh_convention: standard
joint_names: [joint1, joint2, joint3]
joint_types: [revolute, revolute, revolute]
a: [0.0, 0.4, 0.3]
alpha: [1.5707963267948966, 0.0, 0.0]
d: [0.5, 0.0, 0.0]
theta: [0.0, 0.0, 0.0]
base_transform: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
tool_transform: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
lower_limits: []
upper_limits: []
