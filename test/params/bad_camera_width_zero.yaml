/**:
  ros__parameters:
    width: 0
