#!/usr/bin/env bash
# Optional: install the real `ros2` command line and `ros2 launch` into .venv, for machines
# without /opt/ros/jazzy (where ROS itself brings them). Run after, or instead of, make setup:
#   scripts/setup_cli.sh [WHEELS_DIR]
# WHEELS_DIR (or POSE_TOOLS_CLI_WHEELS; default ../shared/ros2cli-wheels beside the repository)
# holds wheels of the public jazzy ros2cli, rosidl_runtime_py, launch and launch_ros, and the
# definition of composition_interfaces (which launch_ros imports and no wheel provides): it is
# colcon-built into build/ and install/ beside our packages. Idempotent: a second run only checks.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-61}"

scripts/setup.sh
if [ -f /opt/ros/jazzy/setup.bash ]; then
  echo "setup_cli: /opt/ros/jazzy provides ros2 and ros2 launch: nothing to install"
  exit 0
fi

wheels=${1:-${POSE_TOOLS_CLI_WHEELS:-$here/../shared/ros2cli-wheels}}
if ! compgen -G "$wheels/*.whl" > /dev/null || [ ! -d "$wheels/composition_interfaces" ]; then
  echo "setup_cli: no ros2cli wheels and composition_interfaces in $wheels" >&2
  exit 1
fi
wheels=$(cd "$wheels" && pwd)

stamp=.venv/.pose_tools_cli
wanted=$( (cat requirements/cli.txt; cd "$wheels" && ls ./*.whl) | sha256sum | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ] || [ ! -x .venv/bin/ros2 ]; then
  echo "setup_cli: installing the wheels of $wheels and requirements/cli.txt"
  mkdir -p build
  # --no-deps: the wheels' ROS requirements are the ros-jazzy-* wheels already in the venv.
  if ! { .venv/bin/python -m pip install -q --no-deps "$wheels"/*.whl \
         && .venv/bin/python -m pip install -q -r requirements/cli.txt; } \
       > build/pip-install-cli.log 2>&1; then
    grep -v '^WARNING: Location' build/pip-install-cli.log >&2
    exit 1
  fi
  echo "$wanted" > "$stamp"
fi

# Its own colcon invocation, so make setup's build (which names only our base paths) is
# unchanged; install/setup.bash sources every package of the install tree, this one included.
interfaces_stamp=build/composition_interfaces/.pose_tools_cli_source
interfaces_wanted=$(cd "$wheels/composition_interfaces" && find . -type f | sort | xargs cat \
                    | sha256sum | cut -d' ' -f1)
if [ "$(cat "$interfaces_stamp" 2>/dev/null)" != "$interfaces_wanted" ] \
   || [ ! -f install/composition_interfaces/share/composition_interfaces/package.xml ]; then
  echo "setup_cli: building composition_interfaces (about a minute)"
  scripts/ros_env.sh flock build/.colcon.lock \
    colcon build --symlink-install --base-paths "$wheels/composition_interfaces" \
    --packages-select composition_interfaces \
    --cmake-args -DPython3_EXECUTABLE="$here/.venv/bin/python" -DBUILD_TESTING=OFF \
    --event-handlers console_direct- summary+
  echo "$interfaces_wanted" > "$interfaces_stamp"
fi
scripts/ros_env.sh ros2 pkg prefix composition_interfaces > /dev/null
echo "setup_cli: ros2 and ros2 launch ready (scripts/ros_env.sh ros2 ...)"
