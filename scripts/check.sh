#!/usr/bin/env bash
# Install robustarm and its dev tools into ./.venv, then lint, type-check and run the tests.
# This is the README's test command and what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/pip install -q --disable-pip-version-check -e '.[dev]'
echo "== ruff" && .venv/bin/ruff check src tests examples && .venv/bin/ruff format --check src tests examples
echo "== mypy" && .venv/bin/mypy
echo "== import layers" && .venv/bin/lint-imports
# Two workers, a test file each at a time (module fixtures are not built twice): the numba
# compiles and the campaigns' worker processes keep both cores busy.
echo "== pytest" && .venv/bin/pytest -q -n 2 --dist loadfile
