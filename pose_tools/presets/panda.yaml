# panda: Franka Emika Panda (FR3's predecessor), modified DH (Craig), panda_link0 to the flange.
#
# Source: Franka Control Interface documentation, "Robot and interface specifications",
# section "Denavit-Hartenberg parameters" (frankaemika.github.io/docs/control_parameters.html),
# which uses Craig's convention (A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d)):
#   joint   a [m]     d [m]   alpha [rad]  theta
#   1       0         0.333   0            q1
#   2       0         0       -pi/2        q2
#   3       0         0.316   pi/2         q3
#   4       0.0825    0       pi/2         q4
#   5       -0.0825   0.384   -pi/2        q5
#   6       0         0       pi/2         q6
#   7       0.088     0       pi/2         q7
#   flange  0         0.107   0            0     (fixed: panda_link8 of franka_description)
# Joint limits: the same page, "Limits for Panda" (q_min, q_max per joint) [rad].
# Zero configuration: flange at (0.088, 0, 0.926) with its z axis pointing down. Note that
# q4 = 0 is outside the joint 4 range [-3.0718, -0.0698].
description: 'Franka Emika Panda (modified DH), panda_link0 to the flange (panda_link8)'
dh_convention: modified
joint_names: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5,
              panda_joint6, panda_joint7]
joint_types: [revolute, revolute, revolute, revolute, revolute, revolute, revolute, fixed]
a: [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088, 0.0]
alpha: [0.0, -1.5707963267948966, 1.5707963267948966, 1.5707963267948966,
        -1.5707963267948966, 1.5707963267948966, 1.5707963267948966, 0.0]
d: [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0, 0.107]
theta: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
base_transform: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
tool_transform: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
lower_limits: [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
upper_limits: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
