#!/usr/bin/env bash
# Build the documentation site into ./site and serve it at http://127.0.0.1:8000 (rebuilt on
# every edit). `bash scripts/docs.sh build` only builds (strictly, as CI does).
# Uses ./.venv (made by scripts/check.sh) or makes it, with the docs extra.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/mkdocs ]; then
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -e '.[docs]'
fi
export MPLBACKEND=Agg NO_MKDOCS_2_WARNING=1
if [ "${1:-serve}" = "build" ]; then
  exec .venv/bin/mkdocs build --strict
fi
exec .venv/bin/mkdocs serve --strict -a 127.0.0.1:8000
