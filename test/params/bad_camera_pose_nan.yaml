/**:
  ros__parameters:
    camera_pose: [2.0, 0.0, 0.5, .nan, -0.5, 0.5, 0.5]
