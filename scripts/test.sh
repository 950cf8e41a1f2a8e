#!/usr/bin/env bash
# Every check and test of diarc, Rust and Python, from a fresh clone. Installs what it needs:
# a Python venv in .venv with maturin, numpy, pytest, hypothesis, mcap and pin (Pinocchio, the
# independent oracle). Usage: scripts/test.sh
#
# Each check is a named stage. A failing stage does not stop the others (a stage whose
# prerequisite failed is skipped); the script ends with a table of every stage, its wall time
# in seconds and ok / FAILED / skipped, marks the first failure, and exits 1 if any stage failed
# (130 on Ctrl-C, after printing the table of the stages run so far, the current one marked
# interrupted).
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

stage_names=()
stage_seconds=()
stage_results=()
current_stage=""
current_start=""

now() { date +%s.%N; }

# record NAME SECONDS RESULT
record() {
    stage_names+=("$1")
    stage_seconds+=("$2")
    stage_results+=("$3")
}

# stage NAME COMMAND...: run COMMAND, time it, record the result; returns its exit code.
stage() {
    local name=$1 start rc
    shift
    printf '\n==> [%d] %s\n' "$((${#stage_names[@]} + 1))" "$name"
    start=$(now)
    current_stage=$name
    current_start=$start
    "$@"
    rc=$?
    current_stage=""
    local seconds
    seconds=$(awk -v a="$start" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }')
    if [ "$rc" -eq 0 ]; then
        record "$name" "$seconds" ok
    else
        record "$name" "$seconds" FAILED
        printf '==> FAILED: %s (exit %d, %s s)\n' "$name" "$rc" "$seconds"
    fi
    return "$rc"
}

skip() {
    printf '\n==> [%d] %s: skipped (%s)\n' "$((${#stage_names[@]} + 1))" "$1" "$2"
    record "$1" - "skipped ($2)"
}

print_table() {
    local i first="" failed=0 total
    total=$(awk -v a="$script_start" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }')
    printf '\n%-4s %-58s %9s  %s\n' "#" "stage" "seconds" "result"
    for i in "${!stage_names[@]}"; do
        local mark=""
        if [ "${stage_results[$i]}" = FAILED ] || [ "${stage_results[$i]}" = interrupted ]; then
            failed=$((failed + 1))
            if [ -z "$first" ]; then first=${stage_names[$i]}; mark="   <- first failure"; fi
        fi
        printf '%-4s %-58s %9s  %s%s\n' "$((i + 1))" "${stage_names[$i]}" \
            "${stage_seconds[$i]}" "${stage_results[$i]}" "$mark"
    done
    printf '%-4s %-58s %9s\n' "" "total" "$total"
    if [ "$failed" -gt 0 ]; then
        printf '\n%d stage(s) FAILED; the first: %s\n' "$failed" "$first"
    else
        printf '\nall %d stages ok\n' "${#stage_names[@]}"
    fi
    [ "$failed" -eq 0 ]
}

interrupted() {
    trap - INT TERM
    printf '\n==> interrupted\n' >&2
    if [ -n "$current_stage" ]; then
        record "$current_stage" "$(awk -v a="$current_start" -v b="$(now)" \
            'BEGIN { printf "%.1f", b - a }')" interrupted
    fi
    print_table
    exit 130
}

script_start=$(now)
trap interrupted INT TERM

# Property tests (proptest) draw their cases from a fixed seed, so that a run is reproducible and
# a failure seen once is seen again; set PROPTEST_RNG_SEED (and PROPTEST_CASES) to explore others.
export PROPTEST_RNG_SEED=${PROPTEST_RNG_SEED:-20261217}
printf 'proptest seed: PROPTEST_RNG_SEED=%s\n' "$PROPTEST_RNG_SEED"

# A test run compiles everything once: the incremental cache (4.5 GB after a full run) would
# only cost disk. Each run also reports the disk it used (target/ and .venv/) at the end.
export CARGO_INCREMENTAL=${CARGO_INCREMENTAL:-0}
printf 'free disk at start: %s\n' "$(df -h --output=avail . | tail -1 | tr -d ' ')"

stage "cargo fmt --check" cargo fmt --all -- --check
stage "cargo clippy (-D warnings)" cargo clippy --workspace --all-targets --locked -- -D warnings
# The tests of every crate, without building the examples (clippy --all-targets has checked
# them) or diarc-py (no Rust tests: pytest tests it below, as the built extension module):
# together a quarter of this stage's compile time. Then the documentation examples.
stage "cargo test (workspace: lib, bins, tests)" \
    cargo test --workspace --exclude diarc-py --locked --lib --bins --tests
stage "cargo test --doc (documentation examples)" \
    cargo test --workspace --exclude diarc-py --locked --doc
# The same package selection as above, so that the benches reuse its build (another selection
# unifies other dependency features and rebuilds the workspace).
stage "cargo test --benches (each bench once)" \
    cargo test --workspace --exclude diarc-py --bench '*' --locked -q
stage "cargo doc (-D warnings)" env RUSTDOCFLAGS="-D warnings" \
    cargo doc --workspace --no-deps --locked -q

if stage "Python environment (.venv)" "$root/scripts/python-env.sh"; then
    # shellcheck disable=SC1091
    source "$root/.venv/bin/activate"
    if stage "build and install the Python package (maturin, release)" \
        pip install --quiet --no-deps --force-reinstall "$root/crates/diarc-py"; then
        stage "pytest" python -m pytest -q "$root/tests/python"
        stage "example notebook (headless)" \
            python "$root/scripts/run_notebook.py" "$root/examples/paper_reproduction.ipynb"
    else
        skip "pytest" "no Python package"
        skip "example notebook (headless)" "no Python package"
    fi
else
    for name in "build and install the Python package (maturin, release)" "pytest" \
        "example notebook (headless)"; do
        skip "$name" "no .venv"
    done
fi

trap - INT TERM
printf '\ndisk used: target/ %s, .venv/ %s; free: %s\n' \
    "$(du -sh target 2>/dev/null | cut -f1)" "$(du -sh .venv 2>/dev/null | cut -f1)" \
    "$(df -h --output=avail . | tail -1 | tr -d ' ')"
print_table
