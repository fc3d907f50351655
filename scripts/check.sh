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
echo "== ruff (at ${SECONDS} s)" && .venv/bin/ruff check $LINTED && .venv/bin/ruff format --check $LINTED
# mypy (one core, ~40 s from a clean clone) checks beside the tests, which keep both cores busy
# only part of the time; its report is printed after theirs.
logs="$(mktemp -d)"
.venv/bin/mypy >"$logs/mypy.txt" 2>&1 &
mypy=$!
trap 'kill "$mypy" 2>/dev/null || true' EXIT
echo "== import layers (at ${SECONDS} s)" && .venv/bin/lint-imports
# Two workers, a test file each at a time (module fixtures are not built twice; --dist worksteal
# measured slower: module fixtures built twice, the same loops compiled by both workers). The
# slowest tests are listed, for whoever sizes CI next.
echo "== pytest, mypy beside it (at ${SECONDS} s)" && .venv/bin/pytest -q -n 2 --dist loadfile --durations=15
echo "== mypy (at ${SECONDS} s)"
if ! wait "$mypy"; then cat "$logs/mypy.txt"; exit 1; fi
cat "$logs/mypy.txt"
trap - EXIT
# The notebooks, top to bottom (nbmake; the compiled loops are cached by the tests above), the
# benchmark suite in its quick form (so it cannot rot; it asserts no time), and the
# documentation site, where broken links, missing references and failing figures fail the build:
# three processes side by side, each report printed whole when all are done.
echo "== notebooks, bench --quick and docs, side by side (at ${SECONDS} s)"
.venv/bin/pytest -q -p no:cacheprovider --nbmake docs/notebooks >"$logs/notebooks.txt" 2>&1 &
notebooks=$!
.venv/bin/robustarm bench --quick >"$logs/bench.txt" 2>&1 &
bench=$!
trap 'kill "$notebooks" "$bench" 2>/dev/null || true' EXIT  # one failing stops the others
site=0
MPLBACKEND=Agg NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict -q || site=$?
failed=0
wait "$notebooks" || failed=1
echo "-- notebooks" && cat "$logs/notebooks.txt"
wait "$bench" || failed=1
echo "-- bench --quick" && tail -n 3 "$logs/bench.txt"
trap - EXIT
if [ "$failed" != 0 ]; then cat "$logs/bench.txt"; exit 1; fi
if [ "$site" != 0 ]; then echo "mkdocs build failed"; exit 1; fi
echo "== done in ${SECONDS} s"
