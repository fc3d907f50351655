#!/usr/bin/env bash
# Refresh the check's lock to the newest releases that pyproject.toml's ranges admit, then run
# the whole check (scripts/check.sh) on them. The check installs only what the lock names, so a
# release that breaks something is met here, when someone chooses to upgrade, and not by the
# next person who clones. Commit requirements/ if the check passes; `git checkout requirements`
# goes back to the old lock if it does not.
#   bash scripts/upgrade.sh            refresh every pin, then check
#   bash scripts/upgrade.sh --no-check refresh only
set -euo pipefail
cd "$(dirname "$0")/.."
check=1
for arg in "$@"; do
  case "$arg" in
    --no-check) check=0 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "upgrade.sh: unknown option '$arg' (expected --no-check or --help)" >&2; exit 2 ;;
  esac
done
# uv resolves; a throw-away environment holds the newest uv for that.
tools=$(mktemp -d)
trap 'rm -rf "$tools"' EXIT
python3 -m venv "$tools"
"$tools/bin/pip" install -q --disable-pip-version-check uv
uv="$tools/bin/uv"
old=$(mktemp)
cp requirements/check.txt "$old" 2>/dev/null || : >"$old"
# The lock is universal (every platform's markers and wheel hashes) for Python 3.11, the oldest
# the package supports; the flags are here only, and the lock's header names this script.
"$uv" pip compile pyproject.toml --extra dev --extra docs --extra bench --universal --python-version 3.11 \
  --generate-hashes --upgrade --quiet --custom-compile-command "bash scripts/upgrade.sh" \
  -o requirements/check.txt
echo "uv" | "$uv" pip compile - --generate-hashes --upgrade --quiet \
  --custom-compile-command "bash scripts/upgrade.sh" -o requirements/uv.txt
python3 scripts/lock_check.py --changes "$old" requirements/check.txt
rm -f "$old"
if [ "$check" = 1 ]; then
  bash scripts/check.sh
fi
