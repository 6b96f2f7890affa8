/**:
  ros__parameters:
    fx: wide
