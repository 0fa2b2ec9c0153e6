"""Every package under src/ builds with colcon and its installed executables run.

On a full ROS 2 install `colcon build` in ros_ws/ and `ros2 run <pkg> <exe>` use the same
layout: executables in install/<pkg>/lib/<pkg>/.
"""

import configparser
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent


def _packages():
    return sorted(p.parent.name for p in (REPO / 'src').glob('*/package.xml'))


def _console_scripts(pkg: str) -> list[str]:
    """console_scripts names declared by a package's setup.py (setup() intercepted)."""
    import runpy

    import setuptools
    captured = {}
    original, cwd = setuptools.setup, os.getcwd()
    setuptools.setup = lambda **kwargs: captured.update(kwargs)
    try:
        os.chdir(REPO / 'src' / pkg)
        runpy.run_path('setup.py')
    finally:
        setuptools.setup = original
        os.chdir(cwd)
    entries = captured.get('entry_points', {}).get('console_scripts', [])
    return [entry.split('=')[0].strip() for entry in entries]


@pytest.mark.slow
def test_colcon_build_installs_ros2_run_layout(tmp_path):
    ws = tmp_path / 'ws'
    shutil.copytree(REPO / 'src', ws / 'src', ignore=shutil.ignore_patterns(
        '__pycache__', '*.egg-info', 'build'))
    env = dict(os.environ, PATH=f'{VENV_BIN}{os.pathsep}{os.environ["PATH"]}')
    proc = subprocess.run([str(VENV_BIN / 'colcon'), 'build'], cwd=ws, env=env,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    for pkg in _packages():
        cfg = configparser.ConfigParser()
        cfg.read(REPO / 'src' / pkg / 'setup.cfg')
        assert cfg['install']['install_scripts'] == f'$base/lib/{pkg}'
        assert (ws / 'install' / pkg / 'share' / pkg / 'package.xml').exists()
        assert (ws / 'install' / pkg / 'share' / 'ament_index' / 'resource_index' /
                'packages' / pkg).exists()
        for exe in _console_scripts(pkg):
            assert (ws / 'install' / pkg / 'lib' / pkg / exe).exists(), (pkg, exe)
    site = os.pathsep.join(str(p) for p in (ws / 'install').glob('*/lib/python3.*/site-packages'))
    run = subprocess.run([str(ws / 'install/strip_model/lib/strip_model/strip-model'), 'kcrit',
                          '--tension-kgf', '600', '--json'], env=dict(env, PYTHONPATH=site),
                         capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert '"k_crit"' in run.stdout
