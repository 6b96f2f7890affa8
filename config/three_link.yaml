# dh_pose_publisher with the three-link arm of pose_notes.md section 5 (the default preset).
# The preset fills the DH table parameters; any of them can be overridden here.
/**:
  ros__parameters:
    robot_model: three_link
    base_frame: base_link
    end_effector_frame: tool0
