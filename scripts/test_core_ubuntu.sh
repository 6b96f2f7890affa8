#!/usr/bin/env bash
# `make test-core-ubuntu`: test/core with Ubuntu 24.04's versions (requirements/ubuntu-24.04.txt:
# Python 3.12, numpy 1.26.4, scipy 1.11.4, OpenCV 4.6.0) in a second virtualenv,
# build/venv-ubuntu-24.04, beside .venv's Python 3.11 and numpy 2. No ROS: the core imports none.
# Idempotent like scripts/setup.sh: the venv is made once and the requirements are installed
# again only when the file changes. Arguments go to pytest after test/core (instead of it when
# the first one is a path under test/core).
# python3.12 is POSE_TOOLS_PYTHON312, else the first python3.12 on PATH, else pyenv's newest 3.12.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
requirements=requirements/ubuntu-24.04.txt
venv=build/venv-ubuntu-24.04

is_python312() {
  [ -n "$1" ] && [ -x "$1" ] && "$1" -c '
import sys, ensurepip, venv
sys.exit(sys.version_info[:2] != (3, 12))' 2>/dev/null
}

find_python312() {
  local pyenv_root candidate
  pyenv_root=$(pyenv root 2>/dev/null || echo "${PYENV_ROOT:-$HOME/.pyenv}")
  # Newest first: 3.12.10 before 3.12.9.
  for candidate in "${POSE_TOOLS_PYTHON312:-}" "$(command -v python3.12 || true)" \
      $(ls -d "$pyenv_root"/versions/3.12* 2>/dev/null | sort -rV | sed 's|$|/bin/python3.12|') \
      /usr/bin/python3.12 /usr/local/bin/python3.12; do
    if is_python312 "$candidate"; then
      echo "$candidate"
      return 0
    fi
  done
  return 1
}

mkdir -p build
exec 9> build/.venv-ubuntu.lock
flock 9
if ! is_python312 "$venv/bin/python"; then
  if ! python=$(find_python312); then
    echo "test-core-ubuntu: no Python 3.12 with venv found (tried POSE_TOOLS_PYTHON312," \
      "python3.12 on PATH, pyenv's versions/3.12*, /usr/bin/python3.12); install one" \
      "(apt-get install python3.12-venv, or pyenv install 3.12) or set POSE_TOOLS_PYTHON312" >&2
    exit 1
  fi
  echo "test-core-ubuntu: creating $venv ($python)"
  rm -rf "$venv"
  "$python" -m venv "$venv"
fi

stamp=$venv/.pose_tools_requirements
wanted=$(sha256sum "$requirements" | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ]; then
  echo "test-core-ubuntu: installing $requirements"
  if ! PYTHONNOUSERSITE=1 "$venv/bin/python" -m pip install -q --disable-pip-version-check \
      -r "$requirements" > build/pip-install-ubuntu.log 2>&1; then
    grep -v '^WARNING: Location' build/pip-install-ubuntu.log >&2
    exit 1
  fi
  echo "$wanted" > "$stamp"
fi
flock -u 9

# Only this checkout and the venv: no ROS paths, user site-packages or .venv on sys.path.
unset PYTHONHOME
export PYTHONPATH=$here PYTHONNOUSERSITE=1
export POSE_TOOLS_FORBID_SKIPS=${POSE_TOOLS_FORBID_SKIPS:-1}   # everything is installed
"$venv/bin/python" -c '
import platform, cv2, numpy, scipy
print(f"test-core-ubuntu: Python {platform.python_version()}, numpy {numpy.__version__},"
      f" scipy {scipy.__version__}, OpenCV {cv2.__version__}")'
case "${1:-}" in
  test/core*) ;;
  *) set -- test/core "$@" ;;   # options only (-k ...): still test/core, never the whole suite
esac
exec "$venv/bin/python" -m pytest -q -ra "$@"
