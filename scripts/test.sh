#!/usr/bin/env bash
# Every check and test of diarc, Rust and Python, from a fresh clone. Installs what it needs:
# a Python venv in .venv with maturin, numpy, pytest, hypothesis, mcap and pin (Pinocchio, the
# independent oracle). Usage: scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

step() { printf '\n==> %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (-D warnings)"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "cargo test (workspace)"
cargo test --workspace --locked

step "cargo test --benches (each bench once, as a smoke test)"
cargo test --benches --locked -q

step "cargo doc (-D warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked -q

step "Python environment (.venv)"
"$root/scripts/python-env.sh"
# shellcheck disable=SC1091
source "$root/.venv/bin/activate"

step "build and install the Python package (maturin, release)"
pip install --quiet --no-deps --force-reinstall "$root/crates/diarc-py"

step "pytest"
python -m pytest -q "$root/tests/python"
step "example notebook (headless)" && MPLBACKEND=Agg python -c 'import sys, nbformat, nbclient; nb = nbformat.read(sys.argv[1], as_version=4); nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": "examples"}}).execute(); print("executed", sys.argv[1])' "$root/examples/paper_reproduction.ipynb"
