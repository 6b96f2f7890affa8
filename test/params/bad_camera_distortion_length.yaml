/**:
  ros__parameters:
    distortion_model: plumb_bob
    distortion_coefficients: [0.1, 0.2, 0.3]
