#!/usr/bin/env bash
# Install robustarm and its dev tools into ./.venv, then lint, type-check and run the tests.
# This is the README's test command and what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
# The tools and libraries come from the committed lock (requirements/check.txt: every release
# pinned, with its hashes), not from the newest releases pyproject.toml's ranges admit: a release
# that breaks the check is met by `bash scripts/upgrade.sh`, on purpose, not by whoever clones
# next. uv installs it (25 s against pip's 104 s here); pip does it where uv cannot be had.
# --compile-bytecode: pip byte-compiles what it installs, uv only when asked.
if .venv/bin/pip install -q --disable-pip-version-check --require-hashes -r requirements/uv.txt \
  >/dev/null 2>&1; then
  .venv/bin/uv pip sync -q --python .venv/bin/python --require-hashes --compile-bytecode \
    requirements/check.txt
  .venv/bin/uv pip install -q --python .venv/bin/python --no-deps -e .
else
  .venv/bin/pip install -q --disable-pip-version-check --require-hashes -r requirements/check.txt
  .venv/bin/pip install -q --disable-pip-version-check --no-deps -e .
fi
# What was installed is the lock, nothing more or less (pip freeze against it).
.venv/bin/python scripts/lock_check.py requirements/check.txt
# An editable install compiles no bytecode (pip does for a normal one), and with
# PYTHONDONTWRITEBYTECODE set, as on this machine, every test process would compile robustarm's
# sources again on import: 0.8 s of each CLI test's and campaign worker's start.
.venv/bin/python -m compileall -q src >/dev/null
LINTED="src tests examples benchmarks scripts"
# One command a line: under `set -e` a failing command that is not the last of an && list
# does not stop the script (ruff's findings were printed and the check went on, green).
echo "== ruff (at ${SECONDS} s)"
.venv/bin/ruff check $LINTED
.venv/bin/ruff format --check $LINTED
# Everything after the lint runs side by side, on the machine's two cores: mypy (one core, ~40 s
# from a clean clone), the documentation site (mkdocs, ~20 s: broken links, missing references
# and failing figures fail the build) and the benchmark suite in its quick form (~30 s; so it
# cannot rot; it asserts no time) start first and fill the moments the tests leave a core idle
# (a worker waiting on a subprocess, the last test file); their reports are printed after the
# tests'. Run one after the other, the phases took ~60 s more (2026-12-21).
logs="$(mktemp -d)"
.venv/bin/mypy >"$logs/mypy.txt" 2>&1 &
mypy=$!
MPLBACKEND=Agg NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict -q >"$logs/site.txt" 2>&1 &
site=$!
.venv/bin/robustarm bench --quick >"$logs/bench.txt" 2>&1 &
bench=$!
trap 'kill "$mypy" "$site" "$bench" 2>/dev/null || true' EXIT  # one failing stops the others
echo "== import layers (at ${SECONDS} s)"
.venv/bin/lint-imports
# Two workers, a test file each at a time (module fixtures are not built twice; --dist worksteal
# measured slower: module fixtures built twice, the same loops compiled by both workers), the
# notebooks among them (nbmake: each runs top to bottom as one test), first: files are handed
# out in the order given, and the Gen3 road's 20 s notebook last left a worker alone at the
# end. The slowest tests are listed, for whoever sizes CI next.
echo "== pytest and the notebooks, mypy, the site and bench --quick beside them (at ${SECONDS} s)"
.venv/bin/pytest -q -n 2 --dist loadfile --durations=15 --nbmake docs/notebooks tests
failed=0
echo "== mypy (at ${SECONDS} s)"
wait "$mypy" || failed=1
cat "$logs/mypy.txt"
echo "== mkdocs build --strict (at ${SECONDS} s)"
wait "$site" || failed=1
cat "$logs/site.txt"
echo "== bench --quick (at ${SECONDS} s)"
if wait "$bench"; then tail -n 3 "$logs/bench.txt"; else cat "$logs/bench.txt"; failed=1; fi
trap - EXIT
if [ "$failed" != 0 ]; then echo "the check failed (above)"; exit 1; fi
echo "== done in ${SECONDS} s"
