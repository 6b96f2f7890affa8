/**:
  ros__parameters:
    robot_model: three_link
    dh_convention: sideways
