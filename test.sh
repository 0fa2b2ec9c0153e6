#!/usr/bin/env bash
# Runs every test (core math, nodes in-process, whole graph as processes).
# Bootstraps .venv/ first. Extra arguments go to pytest, e.g. ./test.sh -k kcrit
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/bootstrap.sh" || exit 1
cd "$root"
# Many small processes on few cores: one BLAS thread each (multi-threaded OpenBLAS
# slows small eigenproblems several-fold when the cores are busy).
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
"$root/.venv/bin/python" -m pytest "$@"
rc=$?
if [ "$rc" -eq 5 ]; then echo "test.sh: pytest collected no tests" >&2; exit 1; fi
exit "$rc"
