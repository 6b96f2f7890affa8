# dh_pose_publisher with the three-link arm of pose_notes.md section 5 (the default preset).
# The preset fills the DH table parameters; any of them can be overridden here.
/**:
  ros__parameters:
    robot_model: three_link
    base_frame: base_link
    end_effector_frame: tool0
    # The URDF of the chain on robot_description (for RViz's RobotModel display).
    publish_robot_description: true
    # compute_ik defaults: a request's 0 (timeout, tolerance, max_restarts) means these; a
    # request timeout above ik_max_timeout is capped to it.
    ik_timeout: 1.0
    ik_max_timeout: 10.0
    ik_max_restarts: 20
    ik_tolerance: 1.0e-10
