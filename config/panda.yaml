# dh_pose_publisher for a Franka Emika Panda (modified DH, 7 joints plus the fixed flange).
/**:
  ros__parameters:
    robot_model: panda
    base_frame: panda_link0
    end_effector_frame: panda_link8
