"""Ctrl-C during tclvm.train stops it after the current iteration, keeps the state where the
current segment began (so that resuming is exactly the uninterrupted run), writes the checkpoint
and raises TrainingInterrupted (a KeyboardInterrupt) holding the model; an exception in
the progress callback stops training the same way and comes back unchanged; training
and evaluation release the GIL."""
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import tclvm


@pytest.fixture(scope="module")
def Y():
    return tclvm.generated_gait()["Y"]


def test_sigint_writes_the_checkpoint_and_resume_goes_on(Y, tmp_path):
    out = tmp_path / "ck.tclvm"

    def progress(p):
        if p.iteration == 7:
            os.kill(os.getpid(), signal.SIGINT)  # what Ctrl-C sends

    with pytest.raises(tclvm.TrainingInterrupted) as e:
        tclvm.train(Y, M=10, iterations=1000, out=str(out), progress=progress)
    assert isinstance(e.value, KeyboardInterrupt)
    assert "interrupted at iteration 7, kept the state at iteration 0" in str(e.value)
    assert "resume=" in str(e.value)
    assert e.value.checkpoint == str(out) and e.value.model.summary.interrupted
    saved = tclvm.Model.load(str(out))
    assert saved.training["iterations"] == 0 and saved.training["termination"] == "SIGNAL"
    np.testing.assert_array_equal(saved.params, e.value.model.params)
    more = tclvm.train(resume=str(out), M=10, iterations=12, out=str(out))
    assert more.training["iterations"] == 12
    np.testing.assert_array_equal(more.params, tclvm.train(Y, M=10, iterations=12).params)
    # Python's own SIGINT handling is back after training.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_ctrl_c_from_outside_the_process(tmp_path):
    out = tmp_path / "outside.tclvm"
    script = textwrap.dedent("""
        import sys, tclvm
        d = tclvm.generated_gait()
        def progress(p):
            if p.iteration == 3:
                print("training", flush=True)
        try:
            tclvm.train(d["Y"], M=10, iterations=100000, out=sys.argv[1], progress=progress)
        except tclvm.TrainingInterrupted as e:
            print("interrupted", e.model.summary.interrupted_at, e.model.summary.iterations, flush=True)
            sys.exit(130)
    """)
    p = subprocess.Popen([sys.executable, "-c", script, str(out)], stdout=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    try:
        assert p.stdout.readline().strip() == "training"
        p.send_signal(signal.SIGINT)
        rest, _ = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130, rest
    at, kept = int(rest.split()[1]), int(rest.split()[2])
    assert at >= 3 and kept < at  # where the interrupted segment began
    assert tclvm.Model.load(str(out)).training["iterations"] == kept


def test_an_exception_in_the_progress_callback_stops_training(Y, tmp_path):
    out = tmp_path / "cb.tclvm"

    class Stop(Exception):
        pass

    def progress(p):
        if p.iteration == 4:
            raise Stop("enough at %d" % p.iteration)

    with pytest.raises(Stop, match="enough at 4"):
        tclvm.train(Y, M=10, iterations=50, out=str(out), progress=progress)
    saved = tclvm.Model.load(str(out))  # as after Ctrl-C: the state where the segment began
    assert saved.training["iterations"] == 0 and saved.training["termination"] == "SIGNAL"


def test_training_releases_the_gil(Y):
    done = threading.Event()
    result = {}

    def work():
        result["model"] = tclvm.train(Y, M=50, iterations=40)
        done.set()

    t = threading.Thread(target=work)
    t0 = time.perf_counter()
    t.start()
    ticks = [t0]
    while not done.is_set():
        time.sleep(0.001)
        ticks.append(time.perf_counter())
    t.join()
    seconds = ticks[-1] - t0
    # With the GIL held through the C++ call, this thread would not run until it returned:
    # one gap as long as the training. Released, it ticks all along.
    longest = max(b - a for a, b in zip(ticks, ticks[1:]))
    assert len(ticks) > 20 and longest < 0.5 * seconds, (len(ticks), longest, seconds)
    assert result["model"].training["iterations"] == 40


def test_python_signal_handlers_run_during_training(Y, tmp_path):
    # Python runs its handlers only where it holds the GIL: before, they waited for train()
    # to return (one call for any number of signals), so signal.alarm could not stop it.
    calls = []
    previous = signal.signal(signal.SIGALRM, lambda signum, frame: calls.append(time.monotonic()))
    try:
        # No progress callback (Python code of one would run the handlers itself); 400
        # iterations take well over the 3 alarms' 0.03 s on any machine.
        signal.setitimer(signal.ITIMER_REAL, 0.01, 0.01)
        start = time.monotonic()
        tclvm.train(Y, M=20, iterations=400)
        end = time.monotonic()
        signal.setitimer(signal.ITIMER_REAL, 0)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    assert len(calls) >= 3 and calls[0] < end - 0.01, (len(calls), end - start)

    class Alarm(Exception):
        pass

    def alarm(signum, frame):
        raise Alarm("time is up")

    out = tmp_path / "alarm.tclvm"
    previous = signal.signal(signal.SIGALRM, alarm)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.3)
        start = time.monotonic()
        with pytest.raises(Alarm, match="time is up"):
            tclvm.train(Y, M=10, iterations=100000, out=str(out))
        assert time.monotonic() - start < 30
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    # Stopped as by Ctrl-C: the checkpoint is written.
    assert tclvm.Model.load(str(out)).training["termination"] == "SIGNAL"
