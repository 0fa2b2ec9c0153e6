#!/usr/bin/env bash
# The main job: the whole line on its default scenario, recorded to bags/.
# Bootstraps .venv/ first. Extra arguments go to `strip-line run` (see docs/line.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/bootstrap.sh"
cd "$root"
# Many small processes on few cores: one BLAS thread each (multi-threaded OpenBLAS
# slows small eigenproblems several-fold when the cores are busy).
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
exec "$root/.venv/bin/strip-line" run "$@"
