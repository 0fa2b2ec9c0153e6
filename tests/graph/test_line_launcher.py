"""strip-line end to end: per-channel controllers, one killed mid-run (5).

Two channel processes (channels 1 and 2; 3-5 have no controller, so their force is zero
from the start and lockstep does not wait for them): per-channel processes are the
costly arrangement on two cores, and two are enough to see that the others go on.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from conftest import Probe

pytestmark = [pytest.mark.ros, pytest.mark.graph]

STRIP_LINE = str(Path(sys.prefix) / 'bin' / 'strip-line')


def test_killed_controller_is_zero_force_reported_and_nothing_else_crashes(ros_env,
                                                                          ros_domain_id,
                                                                          tmp_path):
    config = tmp_path / 'line.yaml'
    config.write_text(yaml.safe_dump({
        'line': {'controllers': 'per_channel', 'channels': [1, 2], 'scheduler': False,
                 'on_node_exit': 'continue', 'log_dir': str(tmp_path / 'log'),
                 'record': False},
        'parameters': {'strip_sim': {'status_period_s': 0.25}},
    }))
    scenario = tmp_path / 'scenario.yaml'
    scenario.write_text(yaml.safe_dump({'name': 'kill', 'duration_s': 5.0,
                                        'initial_tension_kgf': 600, 'events': []}))
    proc = subprocess.Popen([STRIP_LINE, 'run', '--config', str(config), '--scenario',
                             str(scenario), '--lockstep'], env=ros_env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    probe = Probe(ros_domain_id)
    try:
        probe.spin_until(lambda: probe.status and float(probe.status['sim_time_s']) > 1.0,
                         120.0, 'the line to run 1 s')
        assert probe.status['timed_out_channels'] == '3 4 5', probe.status
        pids = yaml.safe_load(next((tmp_path / 'log').glob('*/pids.yaml')).read_text())
        os.killpg(pids['strip_ppf_controller_2'], signal.SIGKILL)
        probe.spin_until(lambda: probe.status['dead_channels'] == '2', 30.0,
                         'the plant to stop waiting for channel 2')
        assert 'channel(s) 2' in probe.status['_message']
        probe.spin_until(lambda: probe.status['timed_out_channels'] == '2 3 4 5', 10.0,
                         'the force of channel 2 to time out to zero')
        t_dead = float(probe.status['sim_time_s'])
        probe.spin_until(lambda: float(probe.status['sim_time_s']) > t_dead + 1.0, 30.0,
                         'the plant to go on without channel 2')
        assert probe.status['timed_out_channels'] == '2 3 4 5'  # channel 1 still answers
        out, _ = proc.communicate(timeout=120.0)
    finally:
        probe.close()
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(timeout=20.0)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
    assert proc.returncode == 1, out
    assert 'node strip_ppf_controller_2' in out and 'exited with code -9' in out, out
    assert "scenario 'kill' finished" in out, out
    assert 'dead node(s): strip_ppf_controller_2\n' in out, out
    assert 'stopped with code' not in out, out  # every other node stopped cleanly
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and any(_alive(p) for p in pids.values()):
        time.sleep(0.05)
    assert not any(_alive(p) for p in pids.values()), 'a node outlived the launcher'


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_ctrl_c_stops_every_node_and_exits_130(ros_env, ros_domain_id, tmp_path):
    config = tmp_path / 'line.yaml'
    config.write_text(yaml.safe_dump({'line': {'log_dir': str(tmp_path / 'log'),
                                               'bag_dir': str(tmp_path / 'bags')}}))
    proc = subprocess.Popen([STRIP_LINE, 'run', '--config', str(config)], env=ros_env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    probe = Probe(ros_domain_id)
    try:
        probe.spin_until(lambda: probe.status and float(probe.status['sim_time_s']) > 0.5,
                         120.0, 'the line to run')
        os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C in the terminal does
        out, _ = proc.communicate(timeout=60.0)
    finally:
        probe.close()
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, out
    assert 'interrupted: stopping the line' in out and 'Traceback' not in out, out
    pids = yaml.safe_load(next((tmp_path / 'log').glob('*/pids.yaml')).read_text())
    assert set(pids) >= {'strip_bag_record', 'strip_sim', 'strip_ppf_controller',
                         'gain_scheduler', 'strip_scenario'}
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and any(_alive(p) for p in pids.values()):
        time.sleep(0.05)
    assert not any(_alive(p) for p in pids.values()), 'a node outlived the launcher'
    bag = next((tmp_path / 'bags').iterdir())
    assert (bag / 'metadata.yaml').exists()  # the recorder closed its bag cleanly
