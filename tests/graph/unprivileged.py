"""Running the line as an unprivileged user from a graph test that runs as root.

The user is ``nobody`` (uid and gid 65534, no supplementary groups, no capabilities) with
an rtprio limit of 0: a user without the limits.d entry of docs/deploy.md, for whom the
kernel refuses SCHED_FIFO (sched(7)).  Where the virtual environment's interpreter lies
under a folder that other users may not traverse (a pyenv Python under ``/root``, mode
0700), the line runs in a private mount namespace in which that folder is replaced by a
world-traversable tmpfs holding only what the line needs of it (``/root/.pyenv``),
bind-mounted back at the same path.  Nothing outside the namespace changes: no
permission of the machine is touched, and the mounts vanish with the namespace.  Where
even that is impossible (no ``unshare``, no mount namespaces, a folder deeper down that
is closed too), the line runs as root without CAP_SYS_NICE and with the rtprio limit 0,
which is what decides SCHED_FIFO as well, and the reason is printed.
"""

from __future__ import annotations

import os
import shlex
import shutil
import stat
import subprocess
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import yaml

NOBODY_UID = NOBODY_GID = 65534
CAP_SYS_NICE = 23
NO_RTPRIO = ('prlimit', '--rtprio=0:0')  # lowering a limit needs no privilege
AS_NOBODY = ('setpriv', f'--reuid={NOBODY_UID}', f'--regid={NOBODY_GID}', '--clear-groups')
ROOT_WITHOUT_SYS_NICE = ('setpriv', '--inh-caps=-sys_nice', '--bounding-set=-sys_nice')


@dataclass
class Unprivileged:
    """How to run a command as the unprivileged user: ``prefix`` goes before it."""
    prefix: tuple
    uid: int  # the real and effective uid the command runs with
    how: str  # one sentence for the test's output


def _closed_ancestor(path: Path) -> Path | None:
    """The outermost folder above `path` that other users may not traverse (no o+x)."""
    for parent in reversed(path.parents):
        try:
            if not parent.stat().st_mode & stat.S_IXOTH:
                return parent
        except OSError:
            return None
    return None


def needed_paths(*extra: Path) -> list[Path]:
    """What the line's processes open: the interpreter, its prefix and base prefix, every
    import path (the venv's site-packages, the repository's src folders), and `extra`."""
    paths = [Path(sys.executable), Path(sys.prefix), Path(sys.base_prefix),
             *(Path(p) for p in sys.path if p), *extra]
    out = []
    for p in paths:
        real = Path(os.path.realpath(p))
        if real.exists() and real not in out:
            out.append(real)
    return out


def bind_back_plan(paths: list[Path]) -> dict[Path, list[Path]]:
    """{closed folder: its entries the line needs} for the paths that other users cannot
    reach (a closed folder further down is left to the trial run to find)."""
    plan: dict[Path, list[Path]] = {}
    for p in paths:
        closed = _closed_ancestor(p)
        if closed is None:
            continue
        child = closed / p.relative_to(closed).parts[0]
        plan.setdefault(closed, [])
        if child not in plan[closed]:
            plan[closed].append(child)
    return plan


def mount_namespace_prefix(plan: dict[Path, list[Path]], stage_root: Path) -> tuple:
    """A prefix that runs the command in a private mount namespace (still as root) where
    each closed folder of `plan` is a tmpfs of mode 0755 holding its needed entries,
    bind-mounted from the real ones.  The tmpfs is filled on a stage folder under
    `stage_root` (the test's own temporary folder) and then moved over the closed one,
    whose real contents stay out of sight of the command."""
    lines = ['set -e']
    for i, (closed, children) in enumerate(sorted(plan.items())):
        stage = stage_root / f'.mount-stage-{i}'
        stage.mkdir(mode=0o700, exist_ok=True)
        q = shlex.quote
        lines.append(f'mount -t tmpfs -o mode=0755,size=1M strip-unprivileged {q(str(stage))}')
        for child in children:
            target = q(str(stage / child.name))
            lines.append(f'mkdir {target}' if child.is_dir() else f'touch {target}')
            lines.append(f'mount --rbind {q(str(child))} {target}')
        lines.append(f'mount --move {q(str(stage))} {q(str(closed))}')
    lines.append('exec "$@"')
    return ('unshare', '--mount', '--propagation', 'private', 'sh', '-c', '\n'.join(lines),
            'sh')


def _runs(prefix: tuple, exe: Path) -> tuple[bool, str]:
    try:
        run = subprocess.run([*prefix, str(exe), '--help'], capture_output=True, text=True,
                             env={'PATH': os.environ.get('PATH', '')}, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return False, str(exc)
    lines = run.stderr.strip().splitlines() or ['']
    return run.returncode == 0, next((x for x in lines if 'denied' in x), lines[-1]).strip()


def unprivileged(work: Path) -> Unprivileged:
    """The unprivileged user for a command whose files are under `work` (a folder of the
    test's own, open to others).  Tries, in order: nobody as is; nobody in a private
    mount namespace that opens the closed folders above the interpreter; root without
    CAP_SYS_NICE (printing why the others failed)."""
    exe = Path(sys.prefix) / 'bin' / 'strip-bag'  # the venv's interpreter, .pth and code
    as_nobody = (*NO_RTPRIO, *AS_NOBODY)
    ok, why = _runs(as_nobody, exe)
    if ok:
        return Unprivileged(as_nobody, NOBODY_UID, f'uid {NOBODY_UID} (nobody)')
    reasons = [f'nobody cannot run {exe} ({why})']
    plan = bind_back_plan(needed_paths(exe, work))
    if not plan:
        reasons.append('no folder closed to other users lies above what the line needs')
    elif shutil.which('unshare') is None:
        reasons.append('unshare (util-linux) is missing')
    else:
        ns = mount_namespace_prefix(plan, work)
        ok, why = _runs((*ns, *as_nobody), exe)
        opened = ', '.join(f'{closed} as a tmpfs with {", ".join(map(str, children))} '
                           'bound back' for closed, children in sorted(plan.items()))
        if ok:
            return Unprivileged((*ns, *as_nobody), NOBODY_UID,
                                f'uid {NOBODY_UID} (nobody) in a private mount namespace: '
                                f'{opened}')
        reasons.append(f'nor in a private mount namespace with {opened} ({why})')
    why = ('cannot run the line as an unprivileged user: ' + '; '.join(reasons)
           + '. Running it as root without CAP_SYS_NICE and with RLIMIT_RTPRIO 0 instead')
    print(why)
    warnings.warn(why, stacklevel=2)  # in the summary of a run without -s too
    return Unprivileged((*NO_RTPRIO, *ROOT_WITHOUT_SYS_NICE), 0,
                        'uid 0 without CAP_SYS_NICE (fallback)')


@dataclass
class ProcessUser:
    uid: tuple[int, ...]  # real, effective, saved, filesystem
    cap_eff: int
    rtprio_limit: str
    policy: int  # os.SCHED_*


def process_user(pid: int) -> ProcessUser:
    fields = {}
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        key, _, value = line.partition(':')
        fields[key] = value.split()
    limits = Path(f'/proc/{pid}/limits').read_text().splitlines()
    rtprio = next(' '.join(line.split()[3:5]) for line in limits
                  if line.startswith('Max realtime priority'))
    return ProcessUser(uid=tuple(int(u) for u in fields['Uid']),
                       cap_eff=int(fields['CapEff'][0], 16), rtprio_limit=rtprio,
                       policy=os.sched_getscheduler(pid))


def line_process_users(log_root: Path, launcher, nodes=('strip_sim',),
                       timeout_s=120.0) -> dict[str, ProcessUser]:
    """{'strip-line' and each node of the launcher's pids.yaml under `log_root`: its user}
    once pids.yaml names `nodes`, read while the line runs (RuntimeError otherwise)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and launcher.poll() is None:
        files = list(log_root.glob('*/pids.yaml'))
        pids = yaml.safe_load(files[0].read_text()) if files else None
        if pids and all(n in pids for n in nodes):
            try:
                return {'strip-line': process_user(launcher.pid),
                        **{name: process_user(pid) for name, pid in pids.items()}}
            except (OSError, StopIteration):
                pass  # a node between two processes: read again
        time.sleep(0.2)
    raise RuntimeError(f'no pids.yaml naming {", ".join(nodes)} under {log_root} while the '
                       f'line ran (exit {launcher.poll()})')
