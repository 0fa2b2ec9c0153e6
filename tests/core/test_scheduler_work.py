"""strip_model.scheduler_work: the gain scheduler node's K_crit jobs, cache fill and
broadband tunings (SchedulerWork), with executors the test runs by hand (a tension on a
built model at once, a coil in the worker, applied only when done and collected; a failed
one keeps the limit and says why; a failed tuning is not asked again until the limit
changes), the sending round (GainSender), the status pacing and the log throttle."""

from concurrent.futures import Future

import pytest

from strip_model.params import kgf_to_n
from strip_model.schedule import GainSchedule, ScheduleSettings, StabilityLimits
from strip_model.schedule_supervision import TuningPlan
from strip_model.scheduler_work import SchedulerWork, at_once, scheduled_tunings

T600, T800, T1000 = kgf_to_n(600.0), kgf_to_n(800.0), kgf_to_n(1000.0)


class ByHand:
    """An executor whose jobs run when the test says (``fail``: they raise instead)."""

    def __init__(self):
        self.queued = []  # (future, fn, args)
        self.fail = None

    def submit(self, fn, *args) -> Future:
        future = Future()
        self.queued.append((future, fn, args))
        return future

    def run(self) -> int:
        done, self.queued = self.queued, []
        for future, fn, args in done:
            if self.fail is not None:
                future.set_exception(self.fail)
            else:
                future.set_result(fn(*args))
        return len(done)


@pytest.fixture(scope='module')
def limits():
    return StabilityLimits()


def _work(schedule, tunings=None):
    pools = ByHand(), ByHand(), ByHand()
    tunings = tunings or scheduled_tunings(5000.0, schedule.k_neg)
    plan = TuningPlan(schedule, tunings)
    return SchedulerWork(schedule, plan, lambda: scheduled_tunings(5000.0, schedule.k_neg),
                         *(p.submit for p in pools)), pools


def test_a_tension_on_a_built_model_is_computed_at_once_a_new_coil_in_the_worker(limits):
    """A tension's limit on a geometry whose model is built is computed by the caller
    (compute True, the job done at once); a coil's, or any limit of a geometry never
    built, goes to the worker and is applied only when done and collected."""
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600, rise_hold_s=0.0,
                                             rise_deadband_n=0.0, tuning='paper'),
                            limits=limits)
    work, (limit_pool, fill, _) = _work(schedule)
    first = schedule.k_target
    assert schedule.observe(T1000, 0.0) == ('rise', pytest.approx(T1000, abs=100.0))
    assert work.compute('rise', schedule.params, T1000)  # the 600 kgf model is built
    assert limit_pool.queued == [] and work.jobs[0][0].done()
    assert work.collect_limits() == [] and work.jobs == []
    assert schedule.k_target > 1.2 * first and schedule.event.startswith('tension rise')
    # a coil's model goes to the worker, even a coil whose model is built
    thin = schedule.coil_params(1.1, 0.6e-3)
    assert not limits.quick(thin)
    assert not work.compute('coil', thin, schedule.limit.tension_n)
    assert not work.compute('coil', schedule.params, schedule.limit.tension_n)
    assert len(limit_pool.queued) == 2
    target = schedule.k_target
    assert work.collect_limits() == [] and schedule.params != thin  # not done yet
    limit_pool.queued.pop()  # (the second one is not needed)
    work.jobs.pop()
    limit_pool.run()
    assert work.collect_limits() == [] and schedule.params == thin
    assert schedule.limit.params == thin and schedule.k_target != target
    # a tension of a geometry never built goes to the worker too
    other = schedule.coil_params(1.3, 0.7e-3)
    assert not work.compute('fall', other, T800) and len(limit_pool.queued) == 1
    assert fill.queued == []  # never through the fill's executor


def test_a_failed_limit_keeps_the_one_in_use_and_says_why(limits):
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600, tuning='paper'),
                            limits=limits)
    work, (limit_pool, _, _) = _work(schedule)
    work.problems['coil'] = 'coil rejected: x'
    target = schedule.k_target
    limit_pool.fail = RuntimeError('mesh exploded')
    assert not work.compute('coil', schedule.coil_params(1.1, 0.6e-3), T800)
    limit_pool.run()
    logs = work.collect_limits()
    assert logs == [('error', 'K_crit computation failed: mesh exploded')]
    assert work.problems == {'coil': 'coil rejected: x', 'model': logs[0][1]}
    assert schedule.k_target == target and work.jobs == []
    # the next success clears it
    limit_pool.fail = None
    assert work.compute('fall', schedule.params, T800)
    assert work.collect_limits() == [] and 'model' not in work.problems
    # at_once: a done future with the result or the exception
    assert at_once(lambda a, b: a + b, 1, 2).result() == 3
    with pytest.raises(ZeroDivisionError):
        at_once(lambda: 1 / 0).result()


def test_the_fill_warms_the_cache_every_step_in_its_own_executor(limits):
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600, tension_max_n=T1000,
                                             tuning='paper'), limits=limits)
    work, (limit_pool, fill, _) = _work(schedule)
    work.fill_cache(0.0)
    assert fill.queued == []
    work.fill_cache(1000.0)  # 600 kgf + 1, 2, 3 kN (+4 kN is above 1000 kgf)
    tensions = [args[1] for _, _, args in fill.queued]
    assert tensions == pytest.approx([T600 + 1000.0 * i for i in (1, 2, 3)])
    work.prefetch(T800)
    assert fill.queued[-1][2] == (schedule.params, T800)
    assert limit_pool.queued == [] and work.jobs == []


def test_tunings_from_their_executor_a_failed_one_not_asked_again(limits):
    schedule = GainSchedule(ScheduleSettings(tension_min_n=T600, rise_hold_s=0.0,
                                             rise_deadband_n=0.0), limits=limits)
    work, (limit_pool, _, tuning_pool) = _work(schedule)
    tuning_pool.fail = RuntimeError('no convergence')
    assert work.update_tuning() == [] and len(tuning_pool.queued) == 1
    assert work.update_tuning() == [] and len(tuning_pool.queued) == 1  # one in flight
    tuning_pool.run()
    logs = work.update_tuning()
    assert logs == [('error', 'broadband tuning failed: no convergence')]
    assert work.problems == {'tuning': logs[0][1]} and schedule.tuning is None
    assert work.update_tuning() == [] and tuning_pool.queued == []  # not retried
    # a new limit asks again; its tuning is applied when collected
    tuning_pool.fail = None
    schedule.observe(T800, 0.0)
    assert work.compute('rise', schedule.params, T800)
    work.collect_limits()
    assert work.update_tuning() == [] and len(tuning_pool.queued) == 1
    tuning_pool.run()
    (severity, event), = work.update_tuning()
    assert severity == 'info' and event.startswith('broadband tuning at')
    assert work.problems == {} and schedule.tuning is not None
    assert schedule.tuning.tension_n == pytest.approx(schedule.limit.tension_n)
    # the magnets' model changed: a new tuner for the new k_neg
    schedule.set_settings(ScheduleSettings(tension_min_n=T600, rise_hold_s=0.0,
                                           rise_deadband_n=0.0,
                                           magnet_negative_stiffness_n_per_m=200.0))
    work.update_tuning()
    assert work.plan.tunings.k_neg == 200.0


def _reply(*accepted):
    from types import SimpleNamespace
    return SimpleNamespace(results=[SimpleNamespace(successful=ok, reason='' if ok else 'range')
                                    for ok in accepted])


def test_gain_sender_round_takes_replies_gives_up_and_cuts_at_once():
    """GainSender as the node drives it: a controller without its parameter service gets
    nothing; a reply is taken on the next round; a rejection is an error; a cut goes even
    with a request in flight; an unanswered request is cancelled and sent again."""
    from strip_model.schedule_supervision import GainPush, LinkState
    from strip_model.scheduler_work import GainSender, reply_outcome
    links = [LinkState('/a'), LinkState('/b')]
    ready = {'/a': True, '/b': False}
    sent = []

    def send(name, k, tuning):
        sent.append((name, k, tuning, Future()))
        return sent[-1][-1]

    sender = GainSender(GainPush(0.1, 2.0, request_timeout_s=3.0), links, ready.get, send)
    assert sender.round(1000.0, None, 0.0, falling=False) == []
    assert [(n, k) for n, k, _, _ in sent] == [('/a', 1000.0)]
    assert links[1].last_error == '/b: parameter service not available'
    sent[0][-1].set_result(_reply(True))
    ready['/b'] = True
    assert sender.round(1000.0, {'filter_frequency_hz': 7.0}, 0.05, falling=False) == []
    assert links[0].acked == 1000.0 and links[1].last_error == ''
    assert [(n, t) for n, _, t, _ in sent[1:]] == [('/a', {'filter_frequency_hz': 7.0}),
                                                   ('/b', {'filter_frequency_hz': 7.0})]
    # a cut at once, with both requests in flight
    sender.round(600.0, {'filter_frequency_hz': 7.0}, 0.06, falling=True)
    assert [(n, k) for n, k, _, _ in sent[3:]] == [('/a', 600.0), ('/b', 600.0)]
    sent[3][-1].set_result(_reply(True, False))
    assert sender.round(600.0, None, 0.07, falling=False) == [
        '/a rejected k_ppf=600.0: range']
    # /b never answers: given up after the timeout (the future cancelled), sent again
    overdue = sender.requests['/b']
    sender.round(600.0, None, 3.2, falling=False)
    assert overdue.cancelled() and sent[-1][:2] == ('/b', 600.0)
    assert reply_outcome(_reply()) == (False, 'no result')


def test_status_pacing_on_a_change_paced_and_periodically():
    from strip_model.scheduler_work import StatusPacing
    pacing = StatusPacing()
    assert pacing.due((1.0, 'a'), 0.0, 0.1, 1.0)  # first: at once
    assert not pacing.due((1.0, 'a'), 0.05, 0.1, 1.0)  # no change
    assert not pacing.due((2.0, 'a'), 0.05, 0.1, 1.0)  # a change, paced
    assert pacing.due((2.0, 'a'), 0.1, 0.1, 1.0)
    assert pacing.due((2.0, 'a'), 0.11, 0.1, 1.0, force=True)
    assert not pacing.due((2.0, 'a'), 1.0, 0.1, 1.0)
    assert pacing.due((2.0, 'a'), 1.11, 0.1, 1.0)  # the period, without a change


def test_log_throttle_one_per_period_and_kind_the_first_at_once():
    from strip_model.scheduler_work import LogThrottle
    throttle = LogThrottle(5.0)
    assert throttle.allow('tension', 100.0)
    assert not throttle.allow('tension', 104.9)  # suppressed: does not restart the period
    assert throttle.allow('reply', 104.9)  # another kind
    assert throttle.allow('tension', 105.0)
    assert not throttle.allow('tension', 109.0)
