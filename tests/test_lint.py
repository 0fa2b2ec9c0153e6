"""The code base passes ruff with the project's ament-flake8-like rules (ruff.toml)."""

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_ruff_clean():
    ruff = Path(sys.executable).parent / 'ruff'
    proc = subprocess.run([str(ruff), 'check', '--output-format', 'concise', 'src', 'tests',
                           'bench', 'scripts'],
                          cwd=REPO, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
