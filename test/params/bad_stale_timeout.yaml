/**:
  ros__parameters:
    stale_timeout: -1.0
