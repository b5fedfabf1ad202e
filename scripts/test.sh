#!/usr/bin/env bash
# Install everything (test extras and Chromium included) and run the whole suite:
# unit and widget tests, nbval on every chapter, and the browser tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-env.sh --test
export MPLBACKEND=Agg
# matplotlib's font cache inside the environment: a per-user cache left broken by another
# run (fonts missing) cannot make the suite fail on font warnings.
export MPLCONFIGDIR="$PWD/.venv/matplotlib"
exec .venv/bin/python -m pytest tests chapters --nbval-lax \
    --nbval-sanitize-with tests/nbval_sanitize.cfg -p no:cacheprovider "$@"
