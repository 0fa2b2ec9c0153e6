#!/usr/bin/env bash
# Creates or refreshes the project's virtual environment in .venv/ (pinned packages from
# requirements.lock, the project's packages from src/ in editable mode). Idempotent: it
# does nothing when the environment already matches the lock file and the package list.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.bootstrap-stamp"
packages=(strip_model strip_ros_common strip_sim strip_ppf_controller gain_scheduler strip_bag strip_line strip_opcua)
present=()
for p in "${packages[@]}"; do [ -f "$root/src/$p/setup.py" ] && present+=("$p"); done
want="$( (cat "$root/requirements.lock"; for p in "${present[@]}"; do cat "$root/src/$p/setup.py" "$root/src/$p/package.xml"; done) | sha256sum | cut -d' ' -f1)"
if [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  exit 0
fi
py="${PYTHON:-}"
if [ -z "$py" ]; then
  for c in python3.11 python3; do
    if command -v "$c" >/dev/null && "$c" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 11))'; then py="$c"; break; fi
  done
fi
[ -n "$py" ] || { echo "bootstrap: Python 3.11 is required (set PYTHON=...)" >&2; exit 1; }
echo "bootstrap: preparing $venv" >&2
[ -x "$venv/bin/python" ] || "$py" -m venv "$venv"
PYTHONWARNINGS=ignore "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$root/requirements.lock"
args=()
for p in "${present[@]}"; do args+=(-e "$root/src/$p"); done
[ ${#args[@]} -eq 0 ] || PYTHONWARNINGS=ignore "$venv/bin/python" -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation "${args[@]}"
# setup.cfg sends console scripts to <prefix>/lib/<pkg>/ (the layout `ros2 run` uses);
# link them into .venv/bin so that they are on the venv's PATH as well.
for p in "${present[@]}"; do
  [ -d "$venv/lib/$p" ] || continue
  for exe in "$venv/lib/$p"/*; do
    [ -f "$exe" ] && [ -x "$exe" ] && ln -sf "$exe" "$venv/bin/$(basename "$exe")"
  done
done
echo "$want" > "$stamp"
