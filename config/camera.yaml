# camera_projector defaults: a 640 x 480 camera (fx = fy = 525 px, no distortion) two metres in
# front of the default three-link arm, looking back at it along -x with the image's up along +z.
# camera_pose is the optical frame (z forward, x right, y down) in world_frame.
/**:
  ros__parameters:
    fx: 525.0
    fy: 525.0
    cx: 319.5
    cy: 239.5
    skew: 0.0
    width: 640
    height: 480
    distortion_model: plumb_bob
    distortion_coefficients: [0.0, 0.0, 0.0, 0.0, 0.0]
    camera_pose: [2.0, 0.0, 0.5, -0.5, -0.5, 0.5, 0.5]
    camera_frame: camera_optical_frame
    world_frame: base_link
