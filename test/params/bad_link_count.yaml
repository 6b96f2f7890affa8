/**:
  ros__parameters:
    robot_model: three_link
    a: [0.0, 0.4]
