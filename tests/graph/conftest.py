"""Whole-graph test harness: real node processes over DDS on a private domain.

``Graph`` starts nodes as the launcher does (console scripts, one generated parameter
file, process groups), and a probe rclpy node in the test process that records the
plant's truth and status, sets parameters and calls services.  Every process is
reaped at the end, also on failure.
"""

import os
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from ros_domains import reserve_domain

BIN = Path(sys.prefix) / 'bin'


def _priority_prefix() -> list:
    """['nice', '-n', '-10'] where permitted: the node processes of a graph test get a
    larger CPU share than other work on a shared machine.  The controllers judge their
    input timeouts on the wall clock, so a starved lockstep graph (seconds of 50 ms
    stalls at load 7 on 2 cores) resets their filters; the physics tests need the graph
    to run as it would on its own machine."""
    import subprocess
    try:
        ok = subprocess.run(['nice', '-n', '-10', 'true'], capture_output=True).returncode == 0
    except OSError:
        ok = False
    return ['nice', '-n', '-10'] if ok else []


class Probe:
    """Test-side rclpy node: truth, status, diagnostics, commands; parameter calls."""

    def __init__(self, domain_id: int):
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
        from rclpy.experimental import EventsExecutor
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64

        from strip_ros_common import qos, topics
        self.rclpy = rclpy
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node('graph_probe', context=self.ctx)
        self.executor = EventsExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        self.truth_t, self.truth_z = [], []
        self.commands = []
        self.status = None
        self.diag = {}
        n = self.node
        n.create_subscription(JointState, topics.DISPLACEMENT_TRUE, self._on_truth,
                              qos.control_stream(depth=50, deadline_s=None))
        n.create_subscription(DiagnosticStatus, topics.PLANT_STATUS, self._on_status,
                              qos.latched())
        n.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diag, qos.events())
        # the line's (true) tension: the plant follows it, its meter reports /strip/tension
        self.tension_pub = n.create_publisher(Float64, topics.TENSION_TRUE, qos.latched())
        self.gap_pub = n.create_publisher(JointState, topics.GAPS, qos.control_stream())
        self._param_clients = {}
        self._command_sub = None

    def record_commands(self, on: bool = True) -> None:
        """Subscribe to /strip/force_command (1 kHz: only while a test needs it)."""
        from sensor_msgs.msg import JointState

        from strip_ros_common import qos, topics
        if on and self._command_sub is None:
            self._command_sub = self.node.create_subscription(
                JointState, topics.FORCE_COMMAND, self._on_command,
                qos.control_stream(depth=50, deadline_s=None))
        elif not on and self._command_sub is not None:
            self.node.destroy_subscription(self._command_sub)
            self._command_sub = None

    def _on_truth(self, msg):
        self.truth_t.append(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
        self.truth_z.append(list(msg.position))

    def _on_command(self, msg):
        self.commands.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9,
                              list(msg.name), list(msg.effort)))

    def _on_status(self, msg):
        self.status = {kv.key: kv.value for kv in msg.values}
        self.status['_message'] = msg.message

    def _on_diag(self, msg):
        self.diag_count = getattr(self, 'diag_count', 0) + 1
        for st in msg.status:
            d = {kv.key: kv.value for kv in st.values}
            d['_message'] = st.message
            d['_level'] = st.level[0] if isinstance(st.level, bytes) else int(st.level)
            self.diag[st.name] = d

    def spin(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def spin_until(self, predicate, timeout_s: float, what: str):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)
            value = predicate()
            if value:
                return value
        raise AssertionError(f'timed out after {timeout_s:g} s waiting for {what}')

    @property
    def sim_time(self) -> float:
        return self.truth_t[-1] if self.truth_t else -1.0

    def wait_sim(self, t_s: float, timeout_s: float = 60.0) -> None:
        self.spin_until(lambda: self.sim_time >= t_s, timeout_s, f'simulated time {t_s:g} s')

    def run_for(self, sim_s: float, timeout_s: float | None = None):
        """Let the simulation advance sim_s; return (t, z) recorded in that span."""
        t0 = self.sim_time
        start = len(self.truth_t)
        self.wait_sim(t0 + sim_s, timeout_s or 20.0 + 6.0 * sim_s)
        return np.array(self.truth_t[start:]), np.array(self.truth_z[start:])

    def controller_faults(self) -> int:
        """Sum over controller channels of their deadline-missed count (/diagnostics)."""
        return sum(int(d.get('deadline_missed', 0)) for n, d in self.diag.items()
                   if n.startswith('strip_ppf_controller'))

    def clean_window(self, sim_s: float, tries: int = 4):
        """run_for(sim_s), repeated until no controller reset its filters in the window (a
        DDS deadline miss of /strip/gaps when the machine stalls: see _priority_prefix)."""
        for _ in range(tries):
            self._fresh_diag()
            before = self.controller_faults()
            t, z = self.run_for(sim_s)
            self._fresh_diag()
            if self.controller_faults() == before:
                return t, z
        raise AssertionError(f'no {sim_s:g} s window without a controller reset in {tries}')

    def _fresh_diag(self, timeout_s: float = 10.0) -> None:
        n = getattr(self, 'diag_count', 0)
        self.spin_until(lambda: getattr(self, 'diag_count', 0) > n + 1, timeout_s,
                        'fresh diagnostics')

    def set_params(self, node_name: str, timeout_s: float = 10.0, **params):
        """Set parameters on a node; returns the list of SetParametersResult."""
        from rclpy.parameter import Parameter
        from rclpy.parameter_client import AsyncParameterClient
        cli = self._param_clients.get(node_name)
        if cli is None:
            cli = self._param_clients[node_name] = AsyncParameterClient(self.node, node_name)
        self.spin_until(cli.services_are_ready, timeout_s, f'parameter services of {node_name}')
        fut = cli.set_parameters([Parameter(k.replace('__', '.'), value=v)
                                  for k, v in params.items()])
        self.spin_until(fut.done, timeout_s, f'set_parameters on {node_name}')
        return fut.result().results

    def call_reset(self, timeout_s: float = 10.0):
        from std_srvs.srv import Trigger
        cli = self.node.create_client(Trigger, '/strip_sim/reset')
        self.spin_until(cli.service_is_ready, timeout_s, 'the plant reset service')
        fut = cli.call_async(Trigger.Request())
        self.spin_until(fut.done, timeout_s, 'the plant reset')
        self.node.destroy_client(cli)
        return fut.result()

    def close(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.ctx)


class Graph:
    """Node processes started like strip-line does, plus a probe."""

    def __init__(self, tmp: Path, env: dict, domain_id: int):
        from strip_line.process import ProcessManager
        self.tmp, self.env, self.domain_id = tmp, env, domain_id
        self.pm = ProcessManager(stop_timeout_s=3.0)
        self.probe = None
        self.params = {}

    def start(self, nodes: dict) -> None:
        """nodes: {node_name: (executable, parameters)}; one parameter file for all."""
        from strip_line.config import nest
        from strip_line.process import Child
        doc = {f'/{name}': {'ros__parameters': nest(params)}
               for name, (_, params) in nodes.items()}
        path = self.tmp / 'params.yaml'
        path.write_text(yaml.safe_dump(doc))
        self.probe = Probe(self.domain_id)
        prefix = _priority_prefix()
        for name, (exe, _) in nodes.items():
            argv = prefix + [str(BIN / exe), '--ros-args', '--params-file', str(path),
                             '-r', f'__node:={name}']
            self.pm.start(Child(name, argv, self.tmp / f'{name}.log', env=self.env))

    def child(self, name):
        return next(c for c in self.pm.children if c.name == name)

    def assert_alive(self) -> None:
        dead = [(c.name, c.poll(), c.tail(6)) for c in self.pm.exited()]
        assert not dead, f'node(s) died: {dead}'

    def stop(self) -> dict:
        try:
            if self.probe is not None:
                self.probe.close()
        finally:
            return self.pm.stop_all()


@pytest.fixture(scope='module')
def module_ros_env():
    """(env, domain_id): a domain reserved for the module, with localhost discovery."""
    reservation = reserve_domain()
    domain = reservation.domain_id
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONUNBUFFERED='1', OPENBLAS_NUM_THREADS='1')
    env.pop('ROS_STATIC_PEERS', None)
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv('ROS_DOMAIN_ID', str(domain))
        mp.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
        yield env, domain
    reservation.release()


def sine_amplitude(t: np.ndarray, z: np.ndarray, f_hz: float) -> np.ndarray:
    """Least-squares amplitude of the f_hz component of each column of z (with offset)."""
    basis = np.column_stack([np.sin(2 * np.pi * f_hz * t), np.cos(2 * np.pi * f_hz * t),
                             np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, z, rcond=None)
    return np.hypot(coef[0], coef[1])


@pytest.fixture(scope='session')
def steady_reference(tmp_path_factory):
    """Phase table (strip-bag analyze) of linerun.SHORT_SCENARIO run once on one host in
    lockstep, recorded without incident: what the supervision and two-host tests compare
    their runs with.  A fixed gain, so that each tension level is one steady phase."""
    from linerun import (
        STEADY_LINE,
        STEADY_PARAMETERS,
        finish,
        phase_table,
        start_line,
        the_bag,
        write_files,
    )
    reservation = reserve_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(reservation.domain_id),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
    env.pop('ROS_STATIC_PEERS', None)
    try:
        tmp = tmp_path_factory.mktemp('reference')
        config, scenario = write_files(tmp, STEADY_LINE, STEADY_PARAMETERS)
        rc, out = finish(start_line(config, scenario, env, '--lockstep', nice=True))
        assert rc == 0, out
        return phase_table(the_bag(tmp), tmp / 'analysis')
    finally:
        reservation.release()
