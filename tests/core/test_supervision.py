"""Process supervision of the launcher without ROS: classes, back-off, restarts, policy."""

import os
import signal
import sys
import time

import pytest
from strip_line.config import ConfigError, load_config, on_node_exit_policy
from strip_line.process import NON_CRITICAL, Child, ProcessManager, RestartPolicy


def test_back_off_doubles_up_to_its_limit():
    p = RestartPolicy(initial_s=0.5, factor=2.0, max_s=3.0)
    assert [p.delay_s(n) for n in (1, 2, 3, 4, 5)] == [0.5, 1.0, 2.0, 3.0, 3.0]


def test_on_node_exit_per_class():
    assert on_node_exit_policy('continue') == {'critical': 'continue',
                                               'non_critical': 'restart'}
    assert on_node_exit_policy({'non_critical': 'stop'}) == {'critical': 'stop',
                                                             'non_critical': 'stop'}
    with pytest.raises(ConfigError, match='non_critical must be one of'):
        on_node_exit_policy({'non_critical': 'explode'})
    with pytest.raises(ConfigError, match='unknown process class'):
        on_node_exit_policy({'bridges': 'stop'})
    assert load_config()['line']['on_node_exit'] == {'critical': 'stop',
                                                     'non_critical': 'restart'}


def test_recording_keys_are_checked(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('line: {recording: {keep_gb: -1}}\n')
    with pytest.raises(ConfigError, match=r'line.recording.keep_gb must be a number'):
        load_config(bad)
    bad.write_text('line: {recording: {continuous: false}}\n')
    with pytest.raises(ConfigError, match='nothing would be recorded'):
        load_config(bad)
    bad.write_text('line: {recording: {splits: 3}}\n')
    with pytest.raises(ConfigError, match='unknown line.recording.splits'):
        load_config(bad)


def test_the_packaged_line_splits_its_recording_every_hour():
    """A split releases MCAP's index of the open file (about 6 MB an hour), so a line
    left running for weeks does not grow the recorder's memory."""
    from strip_line.cli import recorder_argv
    rec = load_config()['line']['recording']
    assert rec['split_duration_s'] == 3600
    argv = recorder_argv('strip-bag', 'bags', 'run', 'params.yaml', 'scenario.yaml', rec)
    assert argv[argv.index('--max-bag-duration') + 1] == '3600'


def _sleeper(tmp_path, name, process_class, **kwargs):
    # SIGINT at its default (a background shell, e.g. nohup, passes it on ignored)
    argv = [sys.executable, '-c', 'import signal, time\n'
            'signal.signal(signal.SIGINT, signal.SIG_DFL)\n'
            'signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})\n'
            'print("up", flush=True)\ntime.sleep(60)\n']
    return Child(name, argv, tmp_path / f'{name}.log', ready_line='up',
                 process_class=process_class, **kwargs)


def test_lost_non_critical_child_is_restarted_with_back_off_critical_is_reported(tmp_path):
    pm = ProcessManager(stop_timeout_s=1.0,
                        restart_policy=RestartPolicy(initial_s=0.3, max_s=0.6))
    restarted_with = []
    rec = _sleeper(tmp_path, 'recorder', NON_CRITICAL,
                   restart_argv=lambda c: restarted_with.append(c.last_exit) or c.argv)
    plant = _sleeper(tmp_path, 'plant', 'critical')
    try:
        pm.start(rec, ready_timeout_s=20)
        pm.start(plant, ready_timeout_s=20)
        first_pid = rec.pid
        delays = []
        for kill in range(3):
            os.killpg(rec.pid, signal.SIGKILL)
            t_kill = time.monotonic()
            deadline = t_kill + 20
            kinds = []
            while 'restarted' not in kinds and time.monotonic() < deadline:
                kinds += [e.kind for e in pm.supervise()]
                assert pm.exited() == []  # a supervised loss is never reported as a death
                time.sleep(0.02)
            assert kinds == ['lost', 'restarted'], kinds
            delays.append(time.monotonic() - t_kill)
            assert rec.ready.wait(20)
        assert rec.restarts == 3 and rec.pid != first_pid
        assert restarted_with == [-signal.SIGKILL] * 3
        # back-off 0.3, 0.6, 0.6 s (never sooner)
        assert delays[0] >= 0.3 and delays[1] >= 0.6 and delays[2] >= 0.6, delays
        assert [e.kind for e in pm.events] == ['lost', 'restarted'] * 3
        assert 'exited with code -9' in pm.events[0].text
        os.killpg(plant.pid, signal.SIGKILL)
        deadline = time.monotonic() + 10
        while not pm.exited() and time.monotonic() < deadline:
            time.sleep(0.02)
        assert pm.exited() == [plant]
        assert pm.supervise() == []  # a critical child is the caller's
    finally:
        codes = pm.stop_all()
    assert codes['recorder'] == -signal.SIGINT
    assert rec.log_path.read_text().splitlines().count('up') == 4  # one log, 4 starts


def test_without_policy_a_non_critical_exit_is_reported(tmp_path):
    pm = ProcessManager(stop_timeout_s=1.0, restart_policy=None)
    rec = _sleeper(tmp_path, 'recorder', NON_CRITICAL)
    try:
        pm.start(rec, ready_timeout_s=20)
        os.killpg(rec.pid, signal.SIGKILL)
        deadline = time.monotonic() + 10
        while not pm.exited() and time.monotonic() < deadline:
            time.sleep(0.02)
        assert pm.exited() == [rec]
        assert pm.supervise() == []
    finally:
        pm.stop_all()


def test_supervisor_status_levels(tmp_path):
    from strip_line.cli import supervisor_status
    pm = ProcessManager(stop_timeout_s=1.0, restart_policy=RestartPolicy(initial_s=30.0))
    rec = _sleeper(tmp_path, 'recorder', NON_CRITICAL)
    try:
        pm.start(rec, ready_timeout_s=20)
        assert supervisor_status(pm, set())[:2] == (0, 'every process running')
        os.killpg(rec.pid, signal.SIGKILL)
        deadline = time.monotonic() + 10
        while not pm.supervise() and time.monotonic() < deadline:
            time.sleep(0.02)
        level, message, values = supervisor_status(pm, set())
        assert level == 1 and 'recorder lost (exit -9), restart in' in message
        assert values['recorder.state'] == 'restarting'
        assert values['recorder.class'] == NON_CRITICAL
    finally:
        pm.stop_all()


def test_dds_defaults_keep_the_line_on_this_host_and_off_domain_0():
    from strip_line.cli import DEFAULT_DOMAIN_ID, ros_environment
    line = load_config()['line']
    env, notes = ros_environment({}, line)
    assert env == {'ROS_DOMAIN_ID': str(DEFAULT_DOMAIN_ID),
                   'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
    assert DEFAULT_DOMAIN_ID != 0
    assert notes == [f'DDS domain {DEFAULT_DOMAIN_ID} (line configuration), discovery '
                     'LOCALHOST (line configuration)']
    # the environment wins, and a line visible on the subnet or on domain 0 is never silent
    env, notes = ros_environment({'ROS_DOMAIN_ID': '0',
                                  'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'}, line)
    assert env == {}
    assert notes[0] == 'DDS domain 0 (environment), discovery SUBNET (environment)'
    assert any('every ROS participant on the subnet' in n and 'not authenticated' in n
               for n in notes), notes
    assert any(n.startswith('warning: domain 0') for n in notes), notes
    # static peers from the configuration
    env, notes = ros_environment({}, dict(line, static_peers=['10.231.0.2', 'hmi']))
    assert env['ROS_STATIC_PEERS'] == '10.231.0.2;hmi'
    assert 'static peers 10.231.0.2;hmi' in notes[0]


def test_only_parts_are_checked():
    from strip_line.cli import _parser
    args = _parser().parse_args(['run', '--only', 'plant'])
    assert args.only == ('plant',)
    args = _parser().parse_args(['run', '--only', 'controllers,scheduler,recorder'])
    assert args.only == ('controllers', 'scheduler', 'recorder')
    with pytest.raises(SystemExit):
        _parser().parse_args(['run', '--only', 'plant,hmi'])


def test_a_plant_host_waits_for_the_recorder_on_the_other_host():
    from strip_line.cli import recording_plan
    assert recording_plan({}, False, None) == (True, True)
    assert recording_plan({'record': False}, False, None) == (False, False)
    assert recording_plan({}, True, None) == (False, False)  # --no-record
    # two hosts: the plant host records nothing itself but holds for the line's recorder
    assert recording_plan({}, False, ('plant',)) == (False, True)
    assert recording_plan({}, False, ('controllers', 'recorder')) == (True, True)
    assert recording_plan({'record': False}, False, ('plant',)) == (False, False)


def test_the_recorder_stopped_last_gets_its_own_stop_timeout(tmp_path):
    """A recorder that needs 1 s to write out its queue after SIGINT is not cut off by
    the nodes' short stop timeout (a SIGKILL would leave its split without an index)."""
    # the default KeyboardInterrupt handler, whatever the test process passes on
    slow = ('import signal, sys, time\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n'
            'signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})\n'
            'try:\n    print("up", flush=True)\n    time.sleep(60)\n'
            'except KeyboardInterrupt:\n    time.sleep(1.0)\n    sys.exit(0)\n')
    codes = {}
    for last_timeout_s in (5.0, None):
        pm = ProcessManager(stop_timeout_s=0.2)
        pm.start(Child('rec', [sys.executable, '-c', slow], tmp_path / 'rec.log',
                       ready_line='up'), ready_timeout_s=20)
        codes[last_timeout_s] = pm.stop_all(last=('rec',), last_timeout_s=last_timeout_s)
    assert codes[5.0] == {'rec': 0}
    assert codes[None] == {'rec': -signal.SIGTERM}  # cut off after 0.2 s


def test_the_tools_join_the_line_where_strip_line_run_puts_it(monkeypatch, tmp_path):
    """With nothing set, strip-line param/echo/monitor and strip-bag record/play/live use
    the domain and discovery of the line (42, LOCALHOST), not ROS's domain 0."""
    from strip_line.cli import _join_the_line, _parser
    from strip_ros_common.dds import join_the_line, line_environment
    assert line_environment({}) == {'ROS_DOMAIN_ID': '42',
                                    'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
    assert line_environment({'ROS_DOMAIN_ID': '7'}, static_peers=['hmi']) == {
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'ROS_STATIC_PEERS': 'hmi'}
    env = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'}
    assert join_the_line(env) == {'ROS_DOMAIN_ID': '42'} and env['ROS_DOMAIN_ID'] == '42'
    for name in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_STATIC_PEERS'):
        monkeypatch.delenv(name, raising=False)
    _join_the_line(_parser().parse_args(['monitor', '--once']))
    assert os.environ['ROS_DOMAIN_ID'] == '42'
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    cfg = tmp_path / 'line.yaml'
    cfg.write_text('line: {ros_domain_id: 43}\n')
    monkeypatch.delenv('ROS_DOMAIN_ID')
    _join_the_line(_parser().parse_args(['param', 'list', '--config', str(cfg)]))
    assert os.environ['ROS_DOMAIN_ID'] == '43'
    monkeypatch.setenv('ROS_DOMAIN_ID', '9')  # the environment wins
    _join_the_line(_parser().parse_args(['echo', '/strip/gaps', '--config', str(cfg)]))
    assert os.environ['ROS_DOMAIN_ID'] == '9'


def test_a_configuration_error_is_not_restarted(tmp_path):
    """Exit code 2 (bad usage or configuration: its port taken) would repeat at every
    restart: reported once, not restarted; a crash is restarted."""
    from strip_line.cli import supervisor_status
    pm = ProcessManager(stop_timeout_s=1.0, restart_policy=RestartPolicy(initial_s=0.1))
    bad = Child('strip_foxglove', [sys.executable, '-c', 'raise SystemExit(2)'],
                tmp_path / 'fox.log', process_class=NON_CRITICAL)
    try:
        pm.start(bad)
        bad.proc.wait(20)
        events = []
        for _ in range(10):
            events += pm.supervise()
            time.sleep(0.05)
        assert [e.kind for e in events] == ['given_up'], events
        assert 'not restarted' in events[0].text and bad.restarts == 0
        level, message, values = supervisor_status(pm, set())
        assert level == 1 and 'strip_foxglove dead (not restarted, exit 2)' in message
        assert values['strip_foxglove.state'] == 'given up'
        assert pm.exited() == []  # supervised: never a critical loss
    finally:
        pm.stop_all()
