"""The unprivileged user of the graph tests (unprivileged.py), without ROS: a folder closed
to other users is opened in a private mount namespace only, and the user may not use
SCHED_FIFO."""

import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import pytest
from unprivileged import (
    AS_NOBODY,
    CAP_SYS_NICE,
    NO_RTPRIO,
    NOBODY_UID,
    bind_back_plan,
    mount_namespace_prefix,
    process_user,
    unprivileged,
)


@pytest.fixture
def tree():
    """work/closed (0700, like /root) holding tree/data.txt (open) and secret.txt."""
    work = Path(tempfile.mkdtemp(prefix='strip-unpriv-'))
    work.chmod(0o777)
    closed = work / 'closed'
    (closed / 'tree').mkdir(parents=True)
    (closed / 'tree' / 'data.txt').write_text('open\n')
    (closed / 'secret.txt').write_text('closed\n')
    closed.chmod(0o700)
    yield work, closed
    shutil.rmtree(work, ignore_errors=True)


def test_the_plan_opens_only_the_needed_entries_of_a_closed_folder(tree):
    work, closed = tree
    data = closed / 'tree' / 'data.txt'
    assert bind_back_plan([data, closed / 'tree', work]) == {closed: [closed / 'tree']}
    assert bind_back_plan([work]) == {}


def _needs_root_and(*tools):
    if os.geteuid() != 0:
        pytest.skip('only root can switch to another user and make mount namespaces')
    missing = [t for t in tools if shutil.which(t) is None]
    if missing:
        pytest.skip(f'{", ".join(missing)} (util-linux) needed')


def test_nobody_reads_the_bound_entry_in_the_namespace_and_nothing_changes_outside(tree):
    _needs_root_and('unshare', 'setpriv', 'prlimit')
    work, closed = tree
    data = closed / 'tree' / 'data.txt'
    as_nobody = (*NO_RTPRIO, *AS_NOBODY)
    outside = subprocess.run([*as_nobody, 'cat', str(data)], capture_output=True, text=True)
    assert outside.returncode != 0, outside.stdout  # closed to nobody as it is
    ns = mount_namespace_prefix({closed: [closed / 'tree']}, work)
    script = f'id -u; cat {data}; ls -a {closed}'
    inside = subprocess.run([*ns, *as_nobody, 'sh', '-c', script], capture_output=True,
                            text=True)
    if inside.returncode != 0 and 'unshare' in inside.stderr:
        pytest.skip(f'no mount namespace here: {inside.stderr.strip()}')
    assert inside.returncode == 0, inside.stderr
    uid, text, *listing = inside.stdout.split()
    assert uid == str(NOBODY_UID) and text == 'open', inside.stdout
    assert 'secret.txt' not in listing and 'tree' in listing, listing
    assert closed.stat().st_mode & 0o777 == 0o700  # outside the namespace: as it was
    assert (closed / 'secret.txt').read_text() == 'closed\n'
    assert not list((work / '.mount-stage-0').iterdir())


def test_the_unprivileged_user_may_not_use_sched_fifo(tree):
    _needs_root_and('unshare', 'setpriv', 'prlimit', 'chrt')
    work, _ = tree
    user = unprivileged(work)
    print(f'the unprivileged user: {user.how}')
    refused = subprocess.run([*user.prefix, 'chrt', '-f', '50', 'true'], capture_output=True,
                             text=True)
    assert refused.returncode != 0 and 'not permitted' in refused.stderr, refused
    sleeper = subprocess.Popen([*user.prefix, 'sleep', '30'])
    try:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:  # the prefix execs itself into sleep
            if Path(f'/proc/{sleeper.pid}/exe').resolve().name == 'sleep':
                break
            time.sleep(0.05)
        who = process_user(sleeper.pid)
    finally:
        sleeper.kill()
        sleeper.wait()
    assert who.uid == (user.uid,) * 4 and who.rtprio_limit == '0 0', who
    assert who.policy == os.SCHED_OTHER, who
    assert not who.cap_eff & (1 << CAP_SYS_NICE), who
