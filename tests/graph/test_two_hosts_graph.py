"""The line on two hosts: the plant in one network namespace, the controllers, scheduler,
scenario and recorder in another, joined by a veth pair (the addresses docs/deploy.md
uses).  Discovery the documented Jazzy way: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST with
ROS_STATIC_PEERS naming the other host.  The namespaces are made and removed here; the
tests are skipped where the machine does not allow them (root or CAP_NET_ADMIN needed).

Also the security defaults (a default-configured line is invisible from the other host)
and real time as an unprivileged user.
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from linerun import (
    STEADY_LINE,
    STEADY_PARAMETERS,
    compare_phases,
    finish,
    phase_table,
    start_line,
    stop,
    the_bag,
    write_files,
)
from ros_domains import reserve_domain
from unprivileged import CAP_SYS_NICE, line_process_users, unprivileged

pytestmark = [pytest.mark.ros, pytest.mark.graph]

PLANT_HOST, CABINET_HOST = '10.231.0.1', '10.231.0.2'
PHASE_RMS_REL = 0.05  # lockstep's run-to-run spread under load: test_supervision_graph
PROBE = str(Path(__file__).with_name('netns_probe.py'))


def _ip(*args, check=True):
    run = subprocess.run(['ip', *args], capture_output=True, text=True)
    if check and run.returncode != 0:
        raise RuntimeError(f'ip {" ".join(args)}: {run.stderr.strip()}')
    return run


@pytest.fixture(scope='module')
def hosts():
    """Two network namespaces, 'plant' and 'cabinet', joined by a veth pair."""
    tag = f'ss{os.getpid() % 100000}'
    ns = {'plant': f'{tag}p', 'cabinet': f'{tag}c'}
    link = {'plant': f'{tag}vp', 'cabinet': f'{tag}vc'}
    try:
        made = _ip('netns', 'add', ns['plant'], check=False)
        if made.returncode != 0:
            pytest.skip(f'network namespaces not permitted here: {made.stderr.strip()}')
        _ip('netns', 'add', ns['cabinet'])
        _ip('link', 'add', link['plant'], 'type', 'veth', 'peer', 'name', link['cabinet'])
        for host, addr in (('plant', PLANT_HOST), ('cabinet', CABINET_HOST)):
            _ip('link', 'set', link[host], 'netns', ns[host])
            _ip('-n', ns[host], 'addr', 'add', f'{addr}/24', 'dev', link[host])
            _ip('-n', ns[host], 'link', 'set', 'lo', 'up')
            _ip('-n', ns[host], 'link', 'set', link[host], 'up')
        yield {'ns': ns, 'link': link}
    finally:
        for name in ns.values():
            pids = subprocess.run(['ip', 'netns', 'pids', name], capture_output=True,
                                  text=True).stdout.split()
            for pid in pids:
                try:
                    os.kill(int(pid), signal.SIGKILL)
                except (ProcessLookupError, ValueError):
                    pass
            _ip('netns', 'del', name, check=False)


@pytest.fixture
def domain():
    reservation = reserve_domain()
    yield reservation.domain_id
    reservation.release()


def _host_env(domain_id, peer):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               ROS_STATIC_PEERS=peer, PYTHONUNBUFFERED='1')
    return env


class NetnsProbe:
    """netns_probe.py in a namespace; its JSON lines collected by a thread."""

    def __init__(self, ns, env, seconds, user=()):
        self.proc = subprocess.Popen(['ip', 'netns', 'exec', ns, *user, sys.executable, PROBE,
                                      str(seconds)], env=env, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True)
        self.records = []
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _read(self):
        for line in self.proc.stdout:
            try:
                self.records.append(json.loads(line))
            except json.JSONDecodeError:
                pass

    def wait(self, timeout_s):
        try:
            self.proc.wait(timeout=timeout_s)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
            self._thread.join(5.0)
        return self.records

    def plant(self):
        return [r for r in self.records if r['kind'] == 'plant']


@pytest.mark.timeout(900)  # whole lines on a loaded machine (linerun.finish)
def test_lockstep_on_two_hosts_gives_the_one_host_phase_table(hosts, domain, steady_reference,
                                                              tmp_path):
    ns = hosts['ns']
    # the plant host is stopped when the cabinet's scenario ends: under load its lockstep
    # plant took more than the default 5 s to leave on SIGINT (then SIGTERM: exit 1)
    line = dict(STEADY_LINE, stop_timeout_s=30.0)
    cfg_plant, scenario = write_files(tmp_path / 'plant', line, STEADY_PARAMETERS)
    cfg_cab, _ = write_files(tmp_path / 'cabinet', line, STEADY_PARAMETERS)
    plant = start_line(cfg_plant, scenario, _host_env(domain, CABINET_HOST), '--lockstep',
                       '--only', 'plant', prefix=('ip', 'netns', 'exec', ns['plant']),
                       nice=True)
    cabinet = start_line(cfg_cab, scenario, _host_env(domain, PLANT_HOST), '--lockstep',
                         '--only', 'controllers,scheduler,scenario,recorder',
                         prefix=('ip', 'netns', 'exec', ns['cabinet']), nice=True)
    try:
        rc_cab, out_cab = finish(cabinet)
    finally:
        stop(plant)  # the plant host serves until it is stopped
    rc_plant, out_plant = finish(plant)
    assert rc_cab == 0, out_cab
    assert rc_plant == 0 and 'stopping this part of the line' in out_plant, out_plant
    assert '(plant of the line)' in out_plant and 'static peers 10.231.0.2' in out_plant
    compare_phases(phase_table(the_bag(tmp_path / 'cabinet'), tmp_path / 'analysis'),
                   steady_reference, PHASE_RMS_REL, 'two hosts')


@pytest.mark.timeout(900)  # whole lines on a loaded machine (linerun.finish)
def test_real_time_across_the_link_and_a_link_cut(hosts, domain, tmp_path):
    """Loop closure reported across the link; the veth down for 2 s: the plant's commands
    time out (force zero) and the controllers' inputs fault (ERROR, force zero); both
    recover when the link returns."""
    ns, link = hosts['ns'], hosts['link']
    duration = 20.0  # the scenario (the cabinet's end) well after the checks below
    scenario = {'name': 'link', 'duration_s': duration, 'initial_tension_kgf': 600,
                'events': []}
    # the controllers restart by themselves when the link returns (latch_faults false; by
    # default a faulted channel waits for the operator's reset_faults)
    params = {'strip_ppf_controller': {'latch_faults': False}}
    cfg_plant, scen = write_files(tmp_path / 'plant', {'record': False}, params,
                                  scenario=scenario)
    cfg_cab, _ = write_files(tmp_path / 'cabinet', {'record': False}, params,
                             scenario=scenario)
    plant = start_line(cfg_plant, scen, _host_env(domain, CABINET_HOST), '--realtime',
                       '--only', 'plant', prefix=('ip', 'netns', 'exec', ns['plant']))
    probe_plant = NetnsProbe(ns['plant'], _host_env(domain, CABINET_HOST), duration + 25)
    cabinet = start_line(cfg_cab, scen, _host_env(domain, PLANT_HOST), '--realtime',
                         '--only', 'controllers,scheduler,scenario',
                         prefix=('ip', 'netns', 'exec', ns['cabinet']))
    probe_cab = NetnsProbe(ns['cabinet'], _host_env(domain, PLANT_HOST), duration + 25)
    try:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and not any(
                r['sim_time_s'] > 5.0 for r in probe_plant.plant()):
            time.sleep(0.1)
        assert probe_plant.plant(), 'no plant status'
        t_cut = time.time()
        _ip('-n', ns['plant'], 'link', 'set', link['plant'], 'down')
        time.sleep(2.0)
        _ip('-n', ns['plant'], 'link', 'set', link['plant'], 'up')
        t_back = time.time()
        rc_cab, out_cab = finish(cabinet)
        t_end = time.time()  # the controllers are gone from here on
    finally:
        stop(cabinet)
        stop(plant)
    finish(plant)
    plant_st = probe_plant.wait(30)
    cab_st = probe_cab.wait(30)
    plant_st = [r for r in plant_st if r['kind'] == 'plant']
    assert rc_cab == 0, out_cab
    before = [r for r in plant_st if r['wall'] < t_cut and r['sim_time_s'] > 2.0]
    closed = [r['loops_closed_pct'] for r in before if np.isfinite(r['loops_closed_pct'])]
    assert closed, before
    print(f'real time across the link: loops closed per status period, median '
          f'{np.median(closed):.1f} % (min {min(closed):.1f}, max {max(closed):.1f}) '
          f'over {len(closed)} periods before the cut')
    cut = [r for r in plant_st if t_cut <= r['wall'] <= t_back + 0.3]
    assert any(r['timed_out'] == '1 2 3 4 5' for r in cut), cut  # force zero on all
    ctrl = [r for r in cab_st if r['kind'] == 'diag' and r['name'].startswith(
        'strip_ppf_controller')]
    assert any(r['level'] == 2 and t_cut <= r['wall'] <= t_back + 1.0 for r in ctrl), ctrl
    # recovered: commands back from every channel soon after the link, and after that no
    # more link fault (an odd late command on one channel is real time on a loaded machine)
    recovered = next((r['wall'] for r in plant_st if r['wall'] > t_back
                      and r['timed_out'] == 'none'), None)
    assert recovered is not None and recovered - t_back < 5.0, plant_st[-5:]
    after = [r for r in plant_st if t_back + 3.0 < r['wall'] < min(t_back + 6.0, t_end)]
    assert after and not any(r['timed_out'] == '1 2 3 4 5' for r in after), after
    assert sum(r['timed_out'] == 'none' for r in after) >= 0.8 * len(after), after
    late_ctrl = [r for r in ctrl if t_back + 3.0 < r['wall'] < min(t_back + 6.0, t_end)]
    assert late_ctrl and sum(r['level'] == 2 for r in late_ctrl) <= 0.2 * len(late_ctrl), \
        late_ctrl
    print(f'link cut 2 s: the plant counted every channel timed out (force zero), the '
          f'controllers reported ERROR; commands back {recovered - t_back:.2f} s after the '
          f'link returned')


@pytest.mark.timeout(900)  # whole lines on a loaded machine (linerun.finish)
def test_default_line_as_unprivileged_user_is_invisible_from_the_other_host(hosts, domain):
    """A line started with nothing set (no ROS_DOMAIN_ID, no discovery range) by an
    unprivileged user, in real time: the launcher's defaults (its configured domain,
    LOCALHOST discovery); the line's processes run as that user (uid 65534, no
    capabilities, rtprio limit 0: unprivileged.py), SCHED_FIFO is refused with the
    warning, the loop runs under normal scheduling and the plant warns about late loops.
    A participant of the same user on the other host with subnet discovery on the same
    domain sees nothing of it; one on the line's host sees it."""
    import shutil
    import tempfile
    ns = hosts['ns']
    if shutil.which('setpriv') is None or shutil.which('prlimit') is None:
        pytest.skip('setpriv and prlimit (util-linux) are needed to drop the privileges')
    work = Path(tempfile.mkdtemp(prefix='strip-nobody-'))
    try:
        work.chmod(0o777)
        config, scenario = write_files(
            work, {'record': False, 'ros_domain_id': domain, 'status_period_s': 1.0},
            scenario={'name': 'nobody', 'duration_s': 8.0, 'initial_tension_kgf': 600,
                      'events': []})
        for path in (config, scenario):
            path.chmod(0o644)
        user = unprivileged(work)
        print(f'the line runs as {user.how}')
        env = {k: v for k, v in os.environ.items()
               if k not in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE',
                            'ROS_STATIC_PEERS')}
        env.update(HOME=str(work), ROS_LOG_DIR=str(work / 'ros'), PYTHONUNBUFFERED='1')
        line = start_line(config, scenario, env, '--realtime',
                          prefix=('ip', 'netns', 'exec', ns['plant'], *user.prefix))
        # the probes as the same user (a participant of another user on the host, root
        # here, discovered the line's topics but received none of its messages), each
        # with its own ROS log folder (one made by root first would stop the line's)
        outsider = NetnsProbe(ns['cabinet'], dict(env, ROS_DOMAIN_ID=str(domain),
                                                  ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET',
                                                  ROS_LOG_DIR=str(work / 'ros-outsider')),
                              12.0, user=user.prefix)
        insider = NetnsProbe(ns['plant'], dict(env, ROS_DOMAIN_ID=str(domain),
                                               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                                               ROS_LOG_DIR=str(work / 'ros-insider')),
                             12.0, user=user.prefix)
        try:
            try:
                users = line_process_users(work / 'log', line,
                                           nodes=('strip_sim', 'strip_ppf_controller'))
            except RuntimeError as exc:
                users = exc
            rc, out = finish(line, timeout_s=180.0)
        finally:
            stop(line)
        seen_out = outsider.wait(30)
        seen_in = insider.wait(30)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    assert isinstance(users, dict), f'{users}\n{out}'
    print('processes of the line: ' + ', '.join(
        f'{name} uid {u.uid[0]}, CapEff {u.cap_eff:#x}, rtprio limit {u.rtprio_limit}, '
        f'{"SCHED_OTHER" if u.policy == os.SCHED_OTHER else u.policy}'
        for name, u in users.items()))
    for name, u in users.items():
        assert u.uid == (user.uid,) * 4, (name, u)
        assert u.rtprio_limit == '0 0', (name, u)
        if user.uid == 0:
            assert not u.cap_eff & (1 << CAP_SYS_NICE), (name, u)
        else:
            assert u.cap_eff == 0, (name, u)
    for name in ('strip_sim', 'strip_ppf_controller'):  # the loop: normal scheduling
        assert users[name].policy == os.SCHED_OTHER, (name, users[name])
    assert rc == 0, out
    assert f'DDS domain {domain} (line configuration), discovery LOCALHOST (line ' \
           'configuration)' in out, out
    assert 'warning: SCHED_FIFO priority 50 is not permitted here (needs CAP_SYS_NICE or ' \
           'an rtprio limit of at least 50, here 0' in out, out
    assert 'docs/deploy.md "Real time without root"' in out, out  # how to permit it
    assert 'SCHED_FIFO priority 50 for the plant' not in out, out
    assert 'WARN plant: real time: only' in out, out  # the plant says its loops are late
    graph_out = next(r for r in seen_out if r['kind'] == 'graph')
    assert graph_out['nodes'] == [], graph_out
    assert '/strip/gaps' not in graph_out['topics'], graph_out  # not even discovered
    assert not [r for r in seen_out if r['kind'] in ('plant', 'diag')], seen_out[:3]
    assert any(r['kind'] == 'plant' for r in seen_in), seen_in[-3:]  # there to see
