# dh_pose_publisher for a Franka Emika Panda (modified DH, 7 joints plus the fixed flange).
/**:
  ros__parameters:
    robot_model: panda
    base_frame: panda_link0
    end_effector_frame: panda_link8
    # The URDF of the chain on robot_description (for RViz's RobotModel display).
    publish_robot_description: true
    # compute_ik defaults: a request's 0 (timeout, tolerance, max_restarts) means these; a
    # request timeout above ik_max_timeout is capped to it.
    ik_timeout: 1.0
    ik_max_timeout: 10.0
    ik_max_restarts: 20
    ik_tolerance: 1.0e-10
