#!/usr/bin/env bash
# Install robustarm and its dev tools into ./.venv, then lint, type-check and run the tests.
# This is the README's test command and what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
# uv installs the releases pip would choose (the same 141, checked with pip freeze) in a
# quarter of the time: 25 s against 104 s here, most of CI's install. pip does it where uv
# cannot be had. --compile-bytecode: pip byte-compiles what it installs, uv only when asked.
if .venv/bin/pip install -q --disable-pip-version-check uv >/dev/null 2>&1; then
  .venv/bin/uv pip install -q --python .venv/bin/python --compile-bytecode -e '.[dev,docs]'
else
  .venv/bin/pip install -q --disable-pip-version-check -e '.[dev,docs]'
fi
# An editable install compiles no bytecode (pip does for a normal one), and with
# PYTHONDONTWRITEBYTECODE set, as on this machine, every test process would compile robustarm's
# sources again on import: 0.8 s of each CLI test's and campaign worker's start.
.venv/bin/python -m compileall -q src >/dev/null
LINTED="src tests examples benchmarks scripts/docsite"
echo "== ruff (at ${SECONDS} s)" && .venv/bin/ruff check $LINTED && .venv/bin/ruff format --check $LINTED
echo "== mypy (at ${SECONDS} s)" && .venv/bin/mypy
echo "== import layers (at ${SECONDS} s)" && .venv/bin/lint-imports
# Two workers, a test file each at a time (module fixtures are not built twice): the numba
# compiles and the campaigns' worker processes keep both cores busy (--dist worksteal measured far
# slower: module fixtures built twice, the same loops compiled by both workers). The slowest
# tests are listed, for whoever sizes CI next.
echo "== pytest (at ${SECONDS} s)" && .venv/bin/pytest -q -n 2 --dist loadfile --durations=15
# The notebooks, top to bottom (nbmake; the compiled loops are cached by the tests above), and
# beside them the documentation site, where broken links, missing references and failing
# figures fail the build. Each is one process: side by side they take the longer one's time.
echo "== notebooks and docs, side by side (at ${SECONDS} s)"
.venv/bin/pytest -q -p no:cacheprovider --nbmake docs/notebooks &
notebooks=$!
trap 'kill "$notebooks" 2>/dev/null || true' EXIT  # a failing site build stops the notebooks too
MPLBACKEND=Agg NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict -q
wait "$notebooks"
trap - EXIT
echo "== done in ${SECONDS} s"
