/**:
  ros__parameters:
    default_euler_sequence: 12
