#!/usr/bin/env bash
# Create (or reuse) the project venv in .venv and install the Python tools the tests use.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
# shellcheck disable=SC1091
source .venv/bin/activate
python -m pip install --quiet --upgrade pip
python -m pip install --quiet -r scripts/python-requirements.txt
