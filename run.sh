#!/usr/bin/env bash
# The main job. Bootstraps .venv/ first. Extra arguments go to the command.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/bootstrap.sh"
cd "$root"
exec "$root/.venv/bin/strip-model" summary "$@"
