#!/usr/bin/env bash
# Create .venv (if needed) and install the project into it.
# Usage: bash scripts/setup-env.sh [--test]
#   --test  also install the test extras and Debian's Chromium for the browser tests.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
if ! "$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
    echo "Anima Sandbox needs Python 3.11 or newer; '$PYTHON' is $("$PYTHON" --version 2>&1)." >&2
    echo "Set PYTHON=/path/to/python3.11 and run again." >&2
    exit 1
fi
if [ ! -x .venv/bin/python ]; then
    "$PYTHON" -m venv .venv
fi
VPY=.venv/bin/python
# Every dependency at the version the suite was last run green with, on every machine.
PIN=(-c scripts/constraints.txt)
"$VPY" -m pip install --quiet --upgrade pip

if [ "${1:-}" = "--test" ]; then
    "$VPY" -m pip install --quiet "${PIN[@]}" ".[test]"
    if ! command -v chromium >/dev/null 2>&1 && [ ! -x /usr/bin/chromium ]; then
        if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
            echo "Installing Debian's chromium for the browser tests..."
            apt-get update -qq
            DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
        else
            echo "The browser tests need Chromium at /usr/bin/chromium." >&2
            echo "Install it first, for example: sudo apt-get install chromium" >&2
            exit 1
        fi
    fi
else
    "$VPY" -m pip install --quiet "${PIN[@]}" .
fi
# Reinstall the project itself so the installed copy matches the working tree.
"$VPY" -m pip install --quiet --no-deps --force-reinstall .
