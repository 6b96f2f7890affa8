/**:
  ros__parameters:
    robot_model: three_link
    markers_max_rate: 0.0
