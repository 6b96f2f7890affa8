/**:
  ros__parameters:
    robot_model: three_link
    a: [.nan, 0.4, 0.3]
