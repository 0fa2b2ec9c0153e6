"""A short real session of the graph (strip_sim plant + strip_ppf_controller + recorder).

Phases (wall time after the first gap sample): open loop (K_PPF = 0, K_int = 0), then PPF
and flatness control at 600 kgf (K_PPF = 2000 N/m, K_int = 10), then a tension step to
800 kgf with K_PPF = 2600 N/m.  The plant runs in lockstep (it steps when the controller
has answered, publishing /clock; the controller follows it with use_sim_time) with its
default roller eccentricity, the air knife and a 1 mm crossbow.  Used by the tests, the
bench and to make bags/sample:  python tests/bag/graph_session.py OUT_DIR NAME [PHASE_S]
"""

import signal
import subprocess
import sys
import time
from pathlib import Path

BIN = Path(sys.executable).parent
KGF = 9.80665


def _start(cmd, env):
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)


def _stop(proc, sig=signal.SIGINT, timeout_s=20):
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def _wait_line(proc, text, timeout_s):
    import select
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and proc.poll() is None:
        ready, _, _ = select.select([proc.stdout], [], [], 0.1)
        if ready and text in proc.stdout.readline():
            return True
    return False


def run_session(out_dir, name, env=None, phase_s=4.0, extra_record_args=()):
    """Runs the three phases; returns (bag folder, what was published/commanded)."""
    import rclpy
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    from strip_ros_common import qos, topics
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    params = out_dir / f'{name}.params.yaml'
    params.write_text(
        'strip_sim:\n  ros__parameters:\n    mode: lockstep\n    crossbow.enabled: true\n'
        '    crossbow.depth_m: 0.001\n    air_knife.enabled: true\n'
        'strip_ppf_controller:\n  ros__parameters:\n    use_sim_time: true\n'
        '    k_ppf: 0.0\n    k_int: 0.0\n')
    scenario = out_dir / f'{name}.scenario.yaml'
    scenario.write_text(
        f'name: {name}\ndescription: open loop, PPF at 600 kgf, tension step to 800 kgf\n'
        'phases:\n'
        f'  - {{name: open loop 600 kgf, duration_s: {phase_s}, k_ppf: 0.0, k_int: 0.0}}\n'
        f'  - {{name: PPF 600 kgf, duration_s: {phase_s}, k_ppf: 2000.0, k_int: 10.0}}\n'
        f'  - {{name: PPF 800 kgf, duration_s: {phase_s}, k_ppf: 2600.0, '
        f'tension_kgf: 800.0}}\n')
    procs = []
    rec = _start([str(BIN / 'strip-bag'), 'record', '--output', str(out_dir), '--name', name,
                  '--params-file', str(params), '--scenario', str(scenario),
                  *map(str, extra_record_args)], env)
    procs.append(rec)
    log = {'phases': []}
    context = None
    try:
        if not _wait_line(rec, 'strip-bag: recording to', 30):
            raise RuntimeError('the recorder did not start: ' + rec.stderr.read())
        procs.append(_start([str(BIN / 'strip_sim'), '--ros-args', '--params-file',
                             str(params)], env))
        procs.append(_start([str(BIN / 'strip_ppf_controller'), '--ros-args',
                             '--params-file', str(params)], env))
        context = rclpy.Context()
        rclpy.init(context=context)
        node = rclpy.create_node('session_driver', context=context)
        from rclpy.experimental import EventsExecutor
        executor = EventsExecutor(context=context)
        executor.add_node(node)
        gaps = []
        node.create_subscription(JointState, topics.GAPS, lambda m: gaps.append(1),
                                 qos.control_stream())
        tension_pub = node.create_publisher(Float64, topics.TENSION, qos.latched())
        client = AsyncParameterClient(node, 'strip_ppf_controller')

        def spin_for(seconds):
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                executor.spin_once(timeout_sec=0.01)

        def set_params(**values):
            future = client.set_parameters([Parameter(k, value=float(v))
                                            for k, v in values.items()])
            end = time.monotonic() + 10
            while not future.done() and time.monotonic() < end:
                executor.spin_once(timeout_sec=0.01)
            if not future.done():
                raise RuntimeError(f'parameters {values} not set')
        deadline = time.monotonic() + 90
        while not gaps and time.monotonic() < deadline:
            if any(p.poll() is not None for p in procs):
                raise RuntimeError('a graph process died: ' + ' | '.join(
                    p.stderr.read()[-500:] for p in procs if p.poll() is not None))
            executor.spin_once(timeout_sec=0.05)
        if not gaps:
            raise RuntimeError('the plant published no gaps within 90 s')
        if not client.wait_for_services(timeout_sec=20):
            raise RuntimeError('controller parameter services not found')
        tension_pub.publish(Float64(data=600 * KGF))
        log['phases'].append(('open loop', time.monotonic()))
        spin_for(phase_s)
        set_params(k_ppf=2000.0, k_int=10.0)
        log['phases'].append(('PPF 600 kgf', time.monotonic()))
        spin_for(phase_s)
        tension_pub.publish(Float64(data=800 * KGF))
        set_params(k_ppf=2600.0)
        log['phases'].append(('PPF 800 kgf', time.monotonic()))
        spin_for(phase_s)
        node.destroy_node()
    finally:
        for p in procs[:0:-1]:
            _stop(p)
        _stop(rec)
        if context is not None:
            rclpy.try_shutdown(context=context)
        params.unlink(missing_ok=True)
        scenario.unlink(missing_ok=True)
    log['recorder_rc'] = rec.returncode
    log['recorder_stderr'] = rec.stderr.read() if rec.stderr else ''
    return out_dir / name, log


if __name__ == '__main__':
    phase = float(sys.argv[3]) if len(sys.argv) > 3 else 4.0
    bag, info = run_session(sys.argv[1], sys.argv[2], phase_s=phase)
    print(bag, info['recorder_rc'], info['recorder_stderr'][-300:])
