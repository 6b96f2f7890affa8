/**:
  ros__parameters:
    robot_model: three_link
    lower_limits: [-1.0, 1.0, -1.0]
    upper_limits: [1.0, -1.0, 1.0]
