#!/usr/bin/env bash
# Installs the Python packages of the MuJoCo cross-check (mujoco, numpy) from PyPI into the
# Python that `python3` runs (see pip_install.sh). Idempotent. Set PYTHON to use another interpreter.
set -euo pipefail
exec bash "$(dirname "$0")/pip_install.sh" mujoco,numpy "mujoco>=3.2" numpy
