/**:
  ros__parameters:
    camera_frame: ''
