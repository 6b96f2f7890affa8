/**:
  ros__parameters:
    robot_model: three_link
    serialize_outputs: maybe
