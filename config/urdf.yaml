# dh_pose_publisher for a URDF robot. The robot is the robot_description parameter when it is
# set, otherwise the latest message on the topic robot_description (as robot_state_publisher
# publishes it), e.g.
#   ros2 run pose_tools dh_pose_publisher --ros-args --params-file urdf.yaml \
#     -p robot_description:="$(xacro my_robot.urdf.xacro)" -p end_effector_frame:=tool0
# Beside a running robot_state_publisher, which broadcasts the robot's TF: publish_tf: false.
/**:
  ros__parameters:
    robot_model: urdf
    robot_description: ""     # empty: the topic robot_description
    base_frame: ""            # empty: the root link
    end_effector_frame: ""    # empty: the only leaf link below base_frame
    frame_prefix: ""          # as robot_state_publisher's: in front of every TF frame
    max_description_bytes: 16777216
    publish_tf: true
    # compute_ik defaults: a request's 0 (timeout, tolerance, max_restarts) means these; a
    # request timeout above ik_max_timeout is capped to it.
    ik_timeout: 1.0
    ik_max_timeout: 10.0
    ik_max_restarts: 20
    ik_tolerance: 1.0e-10
