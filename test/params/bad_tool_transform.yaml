/**:
  ros__parameters:
    robot_model: three_link
    tool_transform: [0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0]
