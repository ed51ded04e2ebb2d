#!/usr/bin/env bash
# Installs the Python packages of the vision cross-check (numpy, scipy) from PyPI into the
# Python that `python3` runs (see pip_install.sh). Idempotent. CI does not need them: the
# reference responses the tests read are committed in tests/fixtures/vision_scipy/.
set -euo pipefail
exec bash "$(dirname "$0")/pip_install.sh" numpy,scipy numpy "scipy>=1.10"
