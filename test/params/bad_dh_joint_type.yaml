/**:
  ros__parameters:
    robot_model: three_link
    joint_types: [revolute, revolute, spherical]
