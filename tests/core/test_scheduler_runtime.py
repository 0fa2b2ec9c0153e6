"""strip_model.scheduler_runtime.SchedulerRuntime without ROS: the gain scheduler node's
logic driven as the node drives it, with executors and parameter services the test runs
by hand and a wall clock it sets.  A tension on a built model is sent from its callback;
a coil's model waits for the worker and the timer; a bad reading is rejected, counted
and logged at most every 5 s; a guard trip cuts at once; parameters apply and send; the
first controller's filter settings are read every 2 s for the cross-check."""

from concurrent.futures import Future
from types import SimpleNamespace

import pytest

from strip_model.line_simulation import node_values
from strip_model import scheduler_runtime
from strip_model.params import kgf_to_n
from strip_model.schedule import StabilityLimits
from strip_model.scheduler_runtime import WORKERS, SchedulerRuntime
from strip_model.scheduler_schema import SCHEDULER_SCHEMA
from strip_model.tension_check import CONTROLLER_SETTINGS
from test_scheduler_work import ByHand  # hand-run executor

T600, T800 = kgf_to_n(600.0), kgf_to_n(800.0)
GAPS = [f'gap_{i + 1}' for i in range(5)]
QUICK = {'tuning': 'paper', 'rise_hold_s': 0.0, 'rise_rate_n_per_m_s': 1e5,
         'precompute_step_n': 0.0, 'tension_check.enabled': False}


class Controllers:
    """The controllers' parameter services: every request recorded, answered by hand."""

    def __init__(self):
        self.up = True
        self.sent = []  # (name, k, tuning, future)
        self.asked = []  # (name, names, future)

    def ready(self, name):
        return self.up

    def send(self, name, k, tuning):
        self.sent.append((name, k, tuning, Future()))
        return self.sent[-1][-1]

    def get_controls(self, name, names):
        self.asked.append((name, names, Future()))
        return self.asked[-1][-1]

    def accept_all(self):
        for *_, future in self.sent:
            if not future.done():
                future.set_result(SimpleNamespace(results=[SimpleNamespace(successful=True,
                                                                           reason='')]))


class Rig:
    def __init__(self, **given):
        self.values = node_values(SCHEDULER_SCHEMA, dict(QUICK, **given))
        self.pools = {name: ByHand() for name in WORKERS}
        self.links = Controllers()
        self.logs, self.published = [], 0
        self.wall = 100.0
        self.core = SchedulerRuntime(
            self.values, ['/c1', '/c2'], GAPS, {n: p.submit for n, p in self.pools.items()},
            self.links, lambda severity, text: self.logs.append((severity, text)),
            self._publish, lambda: self.wall, '/gain_scheduler/reset_guard')

    def _publish(self):
        self.published += 1

    def gains(self):
        return [(name, k) for name, k, _, _ in self.links.sent]


@pytest.fixture(scope='module')
def built():
    """One limit cache for every runtime of this module (each model built once)."""
    return StabilityLimits()


@pytest.fixture(autouse=True)
def shared_limits(monkeypatch, built):
    monkeypatch.setattr(scheduler_runtime, 'StabilityLimits', lambda *args, **kw: built)


def test_a_tension_on_a_built_model_is_sent_from_its_callback():
    rig = Rig()
    core, links = rig.core, rig.links
    assert rig.logs[0][0] == 'info' and 'initial K_PPF' in rig.logs[0][1]
    core.tick(0)  # the initial gain to both controllers
    first = core.schedule.k_applied
    assert rig.gains() == [('/c1', first), ('/c2', first)]
    links.accept_all()
    core.tick(20_000_000)
    assert [link.acked for link in core.links] == [first, first]
    published = rig.published
    rig.wall += 0.5
    core.on_tension(T800, 0.04)  # rise rules off: the exact limit now
    high = core.schedule.k_target
    assert high > 1.2 * first and core.work.jobs == [] and rig.pools['k_crit'].queued == []
    assert core.schedule.event.startswith('tension rise') and rig.published > published
    core.tick(40_000_000)  # the ramp (1e5 N/m/s) by the tick's 20 ms
    assert core.schedule.k_applied == high and rig.gains()[-2:] == [('/c1', high),
                                                                   ('/c2', high)]
    links.accept_all()
    rig.wall += 0.5
    n_sent = len(links.sent)
    core.on_tension(T600, 0.06)  # a fall: the exact limit at once, sent before any tick
    assert core.schedule.k_applied == pytest.approx(first)
    assert rig.gains()[n_sent:] == [('/c1', pytest.approx(first)),
                                    ('/c2', pytest.approx(first))]
    assert core.schedule.event.startswith('tension fall')


def test_a_new_coil_waits_for_the_worker_and_the_timer():
    rig = Rig()
    core, links = rig.core, rig.links
    core.tick(0)
    links.accept_all()
    before, n_sent = core.schedule.k_applied, len(links.sent)
    core.on_coil([1.1, 0.6e-3])
    assert ('info', 'new coil 1.1 m x 0.6 mm: rebuilding the strip model') in rig.logs
    assert len(rig.pools['k_crit'].queued) == 1 and core.schedule.k_applied == before
    rig.wall += 3.0
    core.tick(20_000_000)  # not done: nothing changes (a resync of the same gain only)
    assert core.schedule.params.width_m == 1.2
    assert {k for _, k, _, _ in links.sent[n_sent:]} <= {before}
    links.accept_all()
    rig.pools['k_crit'].run()
    rig.wall += 0.2
    core.tick(40_000_000)
    assert core.schedule.params.width_m == 1.1 and core.schedule.k_applied < before
    assert rig.gains()[-1] == ('/c2', core.schedule.k_applied)
    # a bad coil: rejected with the reason, the model kept
    core.on_coil([1.1])
    assert core.problems['coil'].startswith('coil rejected: /strip/coil must carry')
    assert rig.logs[-1][0] == 'error' and 'keeping the model of 1.1 m x 0.6 mm' in rig.logs[-1][1]
    core.on_coil([1.1, 0.6e-3])
    assert 'coil' not in core.problems and len(rig.pools['k_crit'].queued) == 0  # the same


def test_rejected_tensions_counted_kept_and_logged_every_5_s():
    rig = Rig()
    core = rig.core
    core.tick(0)
    gain = core.schedule.k_applied
    for i, bad in enumerate((float('nan'), -5.0, 1e7)):
        rig.wall += 1.0
        core.on_tension(bad, 0.1 * i)
    assert core.rejected_tensions == 3 and core.schedule.k_applied == gain
    assert 'tension' in core.problems and core.counters()['rejected_tensions'] == 3
    errors = [text for severity, text in rig.logs if severity == 'error']
    assert len(errors) == 1 and 'nan' in errors[0]  # the next two within 5 s
    rig.wall += 5.0
    core.on_tension(float('inf'), 1.0)
    assert len([1 for severity, _ in rig.logs if severity == 'error']) == 2
    core.on_tension(T600, 1.1)  # a good reading clears the problem
    assert 'tension' not in core.problems


def test_a_guard_trip_cuts_at_once_even_with_a_request_in_flight():
    rig = Rig()
    core = rig.core
    core.tick(0)  # requests in flight, not answered
    gain = core.schedule.k_applied
    w_ok = [0.015] * 5
    assert not core.on_gaps(GAPS, w_ok[:4], 0.001)  # names and gaps disagree: ignored
    assert core.guard_samples == 0
    assert not core.on_gaps(GAPS, w_ok, 0.001) and core.guard_samples == 1
    out = list(w_ok)
    out[2] = 0.015 - 0.008  # 8 mm towards a magnet: beyond the 6 mm excursion limit
    assert core.on_gaps(list(reversed(GAPS)), list(reversed(out)), 0.002)  # by name
    cap = core.schedule.k_applied
    assert cap == pytest.approx(0.25 * gain) and core.guarded.guard.trip.channel == 3
    assert rig.gains()[-2:] == [('/c1', cap), ('/c2', cap)]
    assert rig.logs[-1][0] == 'error' and 'call /gain_scheduler/reset_guard' in rig.logs[-1][1]
    rig.values['guard_enabled'] = False
    core.set_parameters({'guard_enabled': False})
    assert not core.wants_gaps  # neither the guard nor the cross-check needs the gaps
    assert not core.on_gaps(GAPS, out, 0.003) and core.guard_samples == 2


def test_parameters_apply_and_a_lower_margin_goes_at_once():
    rig = Rig()
    core = rig.core
    core.tick(0)
    rig.links.accept_all()
    core.tick(20_000_000)
    gain = core.schedule.k_applied
    n_sent = len(rig.links.sent)
    core.set_parameters({})  # nothing changed: nothing done
    assert len(rig.links.sent) == n_sent
    rig.values['margin'] = 0.5
    core.set_parameters({'margin': 0.5})
    assert core.schedule.k_applied == pytest.approx(gain * 0.5 / 0.8)
    assert rig.gains()[-2:] == [('/c1', core.schedule.k_applied),
                                ('/c2', core.schedule.k_applied)]
    assert core.schedule.event == 'parameters: margin=0.5' and rig.logs[-1] == (
        'info', 'parameters: margin=0.5')


def test_the_first_controllers_filter_is_read_every_2_s_for_the_cross_check():
    rig = Rig(**{'tension_check.enabled': True})
    core, links = rig.core, rig.links
    assert core.wants_gaps
    core.tick(0)
    assert [(name, names) for name, names, _ in links.asked] == [
        ('/c1', list(CONTROLLER_SETTINGS))]
    rig.wall += 1.0
    core.tick(20_000_000)
    assert len(links.asked) == 1  # in flight
    links.asked[0][2].set_exception(RuntimeError('no such parameter'))
    rig.wall += 0.5
    core.tick(40_000_000)
    assert core.problems['controls'] == ('cannot read /c1 filter settings: no such '
                                         'parameter')
    assert len(links.asked) == 1  # asked 1.5 s ago
    rig.wall += 0.5
    core.tick(60_000_000)
    assert len(links.asked) == 2
    values = [SimpleNamespace(double_value=x) for x in (5.0, 0.7, 5000.0)]
    links.asked[1][2].set_result(SimpleNamespace(values=values))
    core.tick(80_000_000)
    assert 'controls' not in core.problems
    links.up = False
    rig.wall += 5.0
    core.tick(100_000_000)
    assert len(links.asked) == 2  # the service is gone: not asked
    assert core.links[0].last_error == '/c1: parameter service not available'


def test_the_schedule_is_published_on_a_change_paced_and_periodically():
    rig = Rig()
    core = rig.core
    core.publish_schedule(force=True)
    assert rig.published == 1
    core.publish_schedule()
    assert rig.published == 1  # nothing new
    core.schedule.event = 'something'
    rig.wall += 0.05
    core.publish_schedule()
    assert rig.published == 1  # paced by update_period_s (0.1 s)
    rig.wall += 0.06
    core.publish_schedule()
    assert rig.published == 2
    rig.wall += 1.0
    core.publish_schedule()
    assert rig.published == 3  # every diagnostics_period_s without a change


def test_the_ramp_runs_on_the_node_clocks_time_between_ticks():
    rig = Rig(rise_rate_n_per_m_s=500.0)
    core = rig.core
    core.tick(1_000_000_000)
    first = core.schedule.k_applied
    core.on_tension(T800, 1.0)
    assert core.schedule.k_target > first + 100.0 and core.schedule.k_applied == first
    core.tick(1_100_000_000)  # 0.1 s of node time: 50 N/m
    assert core.schedule.k_applied == pytest.approx(first + 50.0)
    core.tick(1_100_000_000)  # no time passed: no step
    assert core.schedule.k_applied == pytest.approx(first + 50.0) and core.ticks == 3
