/**:
  ros__parameters:
    robot_model: ur10x
