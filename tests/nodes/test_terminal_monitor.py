"""`strip-line monitor`: the view of a line status, and the monitor itself in a
pseudo-terminal (tmux) against a publisher of /strip/line_status and /diagnostics."""

import os
import shutil
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest
from rich.console import Console

from strip_line.terminal_monitor import render
from strip_ros_common import status_keys as K

STRIP_LINE = str(Path(sys.prefix) / 'bin' / 'strip-line')
LINE = {K.LINE_TIME_S: '12.345', K.LINE_STATE: 'running', K.CONTROL_MODE: 'vibration+flatness',
        K.TENSION_N: '7845.3', K.K_PPF_N_PER_M: '2611.7', K.K_CRIT_N_PER_M: '3264.6',
        K.MARGIN: '0.8', K.BOW_M: '0.000123', K.VIBRATION_RMS_M: '9.7e-06',
        K.OUTCOME_DB: '-6.4', K.OUTCOME_PCT: '52', K.ALARMS_ACTIVE: '1',
        K.ALARMS_UNACKNOWLEDGED: '1', K.HEALTH_NAME: 'OFF_SPEC'}


def channel(n):
    return {K.GAP_MEAN_M: f'{0.015 + n * 1e-4:.6f}', K.POSITION_M: f'{-n * 1e-4:.6f}',
            K.VIBRATION_RMS_M: f'{n * 1.1e-6:.3e}', K.VIBRATION_PEAK_M: f'{n * 3.3e-6:.3e}',
            K.FORCE_USE_PCT: f'{n * 11}', K.CHANNEL_STATE: 'saturated' if n == 4
            else 'controlling', K.STALE: 'false'}


STATUSES = {K.LINE: (1, 'running, 1 alarm', LINE)}
STATUSES.update({K.channel_status_name(n): (1 if n == 4 else 0, '', channel(n))
                 for n in range(1, 6)})
STATUSES[K.alarm_status_name('channel 4 saturated')] = (
    1, 'force at its limit [180 N] on channel 4', {K.ALARM_ACTIVE: 'true', K.ALARM_ACKNOWLEDGED:
                                           'false', K.ALARM_STATE: 'UNACK_ACTIVE'})
DIAGNOSTICS = {'strip_ppf_controller: channel 4': (1, 'force saturated', {}),
               'strip_sim: plant': (0, 'ok', {})}

EXPECTED = ['gap mean [mm]', 'vib. rms [um]', 'force use [%]',
            'running', 'vibration+flatness', 't=12.3 s', 'tension 800 kgf (7845 N)',
            'K_PPF 2612 / K_crit 3265 N/m', 'margin 0.80', 'bow 0.123 mm',
            'vibration 9.7 um rms', '-6.4 dB', '1 active', 'OFF_SPEC',
            'channel 4 saturated', 'force at its limit [180 N]', 'force saturated']


def rows(text: str) -> dict:
    """Channel table rows: number -> cells."""
    out = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.replace('┃', '│').split('│') if c.strip()]
        if len(cells) >= 7 and cells[0].isdigit():
            out[int(cells[0])] = cells
    return out


def check_view(text: str) -> None:
    for piece in EXPECTED:
        assert piece in text, f'{piece!r} not shown:\n{text}'
    table = rows(text)
    assert sorted(table) == [1, 2, 3, 4, 5], text
    for n, cells in table.items():
        assert cells[1:7] == [f'{15 + n * 0.1:.3f}', f'{-n * 0.1:.3f}', f'{n * 1.1:.1f}',
                              f'{n * 3.3:.1f}', f'{n * 11:.1f}',
                              'saturated' if n == 4 else 'controlling'], cells


def test_render_shows_every_value_of_the_line_status():
    console = Console(record=True, width=150, force_terminal=False)
    console.print(render(STATUSES, DIAGNOSTICS, age_s=0.1))
    text = console.export_text()
    check_view(text)
    assert 'strip_sim: plant' not in text  # OK statuses are left out
    waiting = Console(record=True, width=150)
    waiting.print(render({}, {}))
    assert 'waiting for /strip/line_status' in waiting.export_text()


@pytest.mark.ros
@pytest.mark.skipif(shutil.which('tmux') is None, reason='needs tmux')
def test_monitor_in_a_terminal_shows_what_the_status_topic_carries(rclpy_context,
                                                                   ros_domain_id):
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rclpy.executors import SingleThreadedExecutor

    from strip_ros_common import qos, topics
    node = rclpy.create_node('status_source', context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(node)
    status_pub = node.create_publisher(DiagnosticArray, topics.LINE_STATUS, qos.latched())
    diag_pub = node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())

    def array(statuses):
        return DiagnosticArray(status=[
            DiagnosticStatus(level=bytes([lv]), name=name, message=msg,
                             values=[KeyValue(key=k, value=v) for k, v in values.items()])
            for name, (lv, msg, values) in statuses.items()])
    sock = f'strip-monitor-{uuid.uuid4().hex[:8]}'
    env = f'ROS_DOMAIN_ID={ros_domain_id} ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST'
    subprocess.run(['tmux', '-L', sock, 'new-session', '-d', '-x', '150', '-y', '45',
                    f'env {env} {STRIP_LINE} monitor --rate 5'], check=True,
                   env=dict(os.environ, TERM='xterm-256color'))
    try:
        text, end = '', time.monotonic() + 60
        while time.monotonic() < end:
            status_pub.publish(array(STATUSES))
            diag_pub.publish(array(DIAGNOSTICS))
            executor.spin_once(timeout_sec=0.1)
            text = subprocess.run(['tmux', '-L', sock, 'capture-pane', '-p'],
                                  capture_output=True, text=True).stdout
            if all(p in text for p in EXPECTED) and len(rows(text)) == 5:
                break
            time.sleep(0.2)
        check_view(text)
    finally:
        subprocess.run(['tmux', '-L', sock, 'kill-server'], capture_output=True)
        executor.remove_node(node)
        node.destroy_node()


@pytest.mark.ros
def test_monitor_against_strip_bag_play_of_a_recorded_status(rclpy_context, ros_env, tmp_path):
    """Record the status topics with strip-bag record, stop their publisher, replay with
    strip-bag play: `strip-line monitor --once` shows the recorded values."""
    import signal

    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rclpy.executors import SingleThreadedExecutor

    from strip_ros_common import qos, topics
    bin_dir = Path(sys.prefix) / 'bin'
    node = rclpy.create_node('status_source', context=rclpy_context)
    executor = SingleThreadedExecutor(context=rclpy_context)
    executor.add_node(node)
    status_pub = node.create_publisher(DiagnosticArray, topics.LINE_STATUS, qos.latched())
    diag_pub = node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, qos.events())

    def array(statuses):
        return DiagnosticArray(status=[
            DiagnosticStatus(level=bytes([lv]), name=name, message=msg,
                             values=[KeyValue(key=k, value=v) for k, v in values.items()])
            for name, (lv, msg, values) in statuses.items()])
    rec = subprocess.Popen([str(bin_dir / 'strip-bag'), 'record', '--output', str(tmp_path),
                            '--name', 'status', '--topics', topics.LINE_STATUS,
                            topics.DIAGNOSTICS], env=ros_env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
    try:
        for text in rec.stdout:
            if 'strip-bag: recording to' in text:
                break
        end = time.monotonic() + 4.0
        while time.monotonic() < end:
            status_pub.publish(array(STATUSES))
            diag_pub.publish(array(DIAGNOSTICS))
            executor.spin_once(timeout_sec=0.1)
    finally:
        rec.send_signal(signal.SIGINT)
        rec.communicate(timeout=60)
        node.destroy_publisher(status_pub)
        node.destroy_publisher(diag_pub)
        executor.remove_node(node)
        node.destroy_node()
    env = dict(ros_env, COLUMNS='150')
    play = subprocess.Popen([str(bin_dir / 'strip-bag'), 'play', str(tmp_path / 'status'),
                             '--loop'], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        mon = subprocess.run([STRIP_LINE, 'monitor', '--once', '--timeout', '60'], env=env,
                             capture_output=True, text=True, timeout=120)
    finally:
        play.send_signal(signal.SIGINT)
        play.wait(timeout=30)
    assert mon.returncode == 0, mon.stderr
    check_view(mon.stdout)
