/**:
  ros__parameters:
    robot_model: three_link
    base_frame: ''
