# dh_pose_publisher for a Universal Robots UR5e (standard DH, DH base frame to tool0).
# Joint names match ur_description, so a real /joint_states drives it. To report poses in
# ur_description's base_link instead of the DH base frame, uncomment base_transform (pi about z).
/**:
  ros__parameters:
    robot_model: ur5e
    base_frame: base
    end_effector_frame: tool0
    # base_transform: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    # The URDF of the chain on robot_description (for RViz's RobotModel display).
    publish_robot_description: true
    # compute_ik defaults: a request's 0 (timeout, tolerance, max_restarts) means these; a
    # request timeout above ik_max_timeout is capped to it.
    ik_timeout: 1.0
    ik_max_timeout: 10.0
    ik_max_restarts: 20
    ik_tolerance: 1.0e-10
