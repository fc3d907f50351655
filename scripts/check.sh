#!/usr/bin/env bash
# Install robustarm and its dev tools into ./.venv, then lint, type-check and run the tests.
# This is the README's test command and what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/pip install -q --disable-pip-version-check -e '.[dev,docs]'
LINTED="src tests examples benchmarks scripts/docsite"
echo "== ruff" && .venv/bin/ruff check $LINTED && .venv/bin/ruff format --check $LINTED
echo "== mypy" && .venv/bin/mypy
echo "== import layers" && .venv/bin/lint-imports
# Two workers, a test file each at a time (module fixtures are not built twice): the numba
# compiles and the campaigns' worker processes keep both cores busy.
echo "== pytest" && .venv/bin/pytest -q -n 2 --dist loadfile
# The notebooks, top to bottom (nbmake; the compiled loops are cached by the tests above).
echo "== notebooks" && .venv/bin/pytest -q -p no:cacheprovider --nbmake docs/notebooks
# The documentation site: broken links, missing references and failing figures fail the build.
echo "== docs" && MPLBACKEND=Agg NO_MKDOCS_2_WARNING=1 .venv/bin/mkdocs build --strict -q
