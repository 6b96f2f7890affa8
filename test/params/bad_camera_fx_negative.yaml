/**:
  ros__parameters:
    fx: -5.0
