#!/usr/bin/env bash
# Run a command in the pose_tools ROS environment: the project virtualenv, the ROS 2 Jazzy
# underlay (/opt/ros/jazzy when present, else the PyPI wheels in .venv), our install/ overlay,
# and DDS discovery confined to this machine (the network rule: never multicast off loopback).
#   scripts/ros_env.sh <command> [args...]
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-61}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$here/build/ros_log}"
if [ -f /opt/ros/jazzy/setup.bash ]; then
  # shellcheck disable=SC1091
  source /opt/ros/jazzy/setup.bash
else
  export AMENT_PREFIX_PATH="$here/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
  export CMAKE_PREFIX_PATH="$here/.venv${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
fi
export PATH="$here/.venv/bin:$PATH"
if [ -f "$here/install/setup.bash" ]; then
  # shellcheck disable=SC1091
  COLCON_TRACE='' source "$here/install/setup.bash" 2>/dev/null
fi
exec "$@"
