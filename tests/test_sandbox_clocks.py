"""The sandbox's G holds a call's CPU budget on the clock S's own timer counts.

S's timer (ITIMER_PROF) counts user + system time a tick at a time; the scheduler's exact
clock can lag it (under load by tens of ms, or on purpose by code that runs across each tick
and sleeps between them). An answer S gives after its timer fired (code that caught the
timeout) must never count, whatever the exact clock says.
"""

from __future__ import annotations

import os
import signal
import socket
import struct
import sys
import time

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux CPU clocks")

PROF_SELF = (~0 << 3) | 0  # this process's CPU clock as ITIMER_PROF counts it


def _rides_the_ticks_then_answers(sock: socket.socket) -> None:
    """A student's process: take one request, run only around each tick (charged a whole
    tick for a sliver of CPU) until its CPU timer fires, catch that, and answer."""
    struct.unpack(">Q", sock.recv(8))  # the request's length; its bytes follow
    fired = []
    signal.signal(signal.SIGPROF, lambda *_: fired.append(True))
    signal.setitimer(signal.ITIMER_PROF, 0.25)
    while not fired:
        t = time.clock_gettime(PROF_SELF)
        while time.clock_gettime(PROF_SELF) == t and not fired:
            pass  # spin until a tick is charged ...
        time.sleep(0.003)  # ... then sleep through most of the next one
    sock.sendall(struct.pack(">Q", 2) + b"ok")
    sock.recv(1)  # stay until G has judged


def _forked(serve):
    """A guard's start function: a student's process, forked, that runs ``serve(socket)``."""

    def start(again: bool) -> tuple[int, socket.socket]:
        mine, theirs = socket.socketpair()
        pid = os.fork()
        if pid == 0:
            try:
                mine.close()
                serve(theirs)
            finally:
                os._exit(0)
        theirs.close()
        return pid, mine

    return start


_start = _forked(_rides_the_ticks_then_answers)


def test_an_answer_after_the_students_cpu_timer_fired_never_counts():
    from imukit.course import sandbox

    guard = sandbox._Guard(_start, isolated=False)
    try:
        verdict, answer, used = guard._call(0.2, 30.0, b"x")
    finally:
        with_pid = guard.pid
        guard.sock.close()
        os.waitpid(with_pid, 0)
    # the exact clock saw a fraction of the budget; the timer's clock saw it all run out
    assert (verdict, answer) == ("cpu", b""), (verdict, used)


def _computes_in_bursts(busy_s: float, nap_s: float, for_s: float):
    """A student's process that computes ``busy_s`` then naps ``nap_s``, again and again,
    for ``for_s`` seconds of wall clock, then answers."""

    def serve(sock: socket.socket) -> None:
        struct.unpack(">Q", sock.recv(8))
        end = time.monotonic() + for_s
        while time.monotonic() < end:
            t = time.process_time()
            while time.process_time() - t < busy_s:
                pass
            time.sleep(nap_s)
        sock.sendall(struct.pack(">Q", 2) + b"ok")
        sock.recv(1)

    return _forked(serve)


@pytest.fixture
def proc(monkeypatch):
    """The machine's /proc as the sandbox's worker opens it (G reads S's schedstat there)."""
    from imukit.course import sandbox

    fd = os.open("/proc", os.O_RDONLY | os.O_DIRECTORY)
    monkeypatch.setattr(sandbox, "_PROC_FD", fd)
    yield fd
    os.close(fd)


@pytest.fixture
def idle_s(monkeypatch) -> float:
    """The idle rule judged over 1 s of wall clock instead of IDLE_S (2 s): the same rule
    (checker.IdleWindow, the share of IDLE_SHARE) in half the wait. Returns the window."""
    from imukit.course import checker

    assert checker.IDLE_S == 2.0  # what the rule holds in use (docs/DESIGN.md says 2 s)
    monkeypatch.setattr(checker, "IDLE_S", 1.0)
    return 1.0


def _call(start, budget: float = 20.0, wall: float = 60.0):
    from imukit.course import sandbox

    guard = sandbox._Guard(start, isolated=False)
    t0 = time.monotonic()
    try:
        verdict, answer, used = guard._call(budget, wall, b"x")
    finally:
        guard._end_student()
    return verdict, answer, time.monotonic() - t0


def test_a_call_that_waits_instead_of_computing_is_ended_after_idle_s(proc, idle_s):
    # 1 ms of computing in every 50 ms (a loop of short sleeps, or a wait that polls)
    verdict, answer, waited = _call(_computes_in_bursts(0.001, 0.05, 30.0), wall=8.0)
    assert (verdict, answer) == ("idle", b"") and idle_s <= waited < idle_s + 1.5, waited


def test_a_slow_call_that_computes_is_not_idle_however_long_it_takes(proc, idle_s):
    # a computing call the machine gives a third of a processor, for twice the idle window
    verdict, answer, took = _call(_computes_in_bursts(0.01, 0.02, 2 * idle_s))
    assert (verdict, answer) == ("ok", struct.pack(">Q", 2) + b"ok"), (verdict, took)
    assert took >= 2 * idle_s


@pytest.mark.slow
def test_a_call_starved_of_processor_time_is_computing_not_idle(proc, idle_s):
    # S and 15 busy processes on one processor, all at nice 19: S gets ~1/16 of it, less
    # than IDLE_SHARE, but it waits for the processor, not for something else
    import subprocess

    cpu = sorted(os.sched_getaffinity(0))[-1]
    pin = f"import os; os.sched_setaffinity(0, {{{cpu}}}); os.nice(19)\n"
    hogs = [subprocess.Popen([sys.executable, "-c", pin + "while True: pass"]) for _ in range(15)]

    def serve(sock: socket.socket) -> None:
        os.sched_setaffinity(0, {cpu})
        os.nice(19)
        struct.unpack(">Q", sock.recv(8))
        t = time.process_time()
        while time.process_time() - t < 0.1:  # ~1.6 s of wall clock at 1/16 of a processor
            pass
        sock.sendall(struct.pack(">Q", 2) + b"ok")
        sock.recv(1)

    try:
        time.sleep(0.3)
        verdict, answer, took = _call(_forked(serve))
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    assert took > idle_s, took  # slow enough to be judged
    assert (verdict, answer) == ("ok", struct.pack(">Q", 2) + b"ok"), (verdict, took)
