"""scripts/bench_gpy.py's alternating rounds (interleaved), without GPy: two stand-in models
whose calls take known times. The rounds alternate who goes first, leave out each side's warm
calls, and give per-round ratios of the medians; every call gets parameters not seen before."""
import importlib.util
import pathlib
import sys
import time
import types

import numpy as np


def load_bench_gpy():
    sys.modules.setdefault("GPy", types.ModuleType("GPy"))  # bench_gpy imports it at the top
    path = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "bench_gpy.py"
    spec = importlib.util.spec_from_file_location("bench_gpy", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Timed:
    """A model whose call sleeps `first` seconds on its first call of a run of calls, then `then`."""
    def __init__(self, log, name, first, then):
        self.log, self.name, self.first, self.then = log, name, first, then
        self.optimizer_array = np.zeros(4)
        self.params = np.zeros(4)
        self.seen = []

    def __call__(self, theta):
        cold = not self.log or self.log[-1] != self.name
        self.log.append(self.name)
        self.seen.append(theta.copy())
        time.sleep(self.first if cold else self.then)


def test_rounds_alternate_skip_the_warm_calls_and_ratio_the_medians():
    bench = load_bench_gpy()
    log = []
    gpy = Timed(log, "gpy", first=0.2, then=0.03)
    tcl = Timed(log, "tclvm", first=0.2, then=0.01)
    gpy._objective_grads, tcl.objective_gradient = gpy, tcl
    g, t, ratios = bench.interleaved(gpy, tcl, rounds=4, rng=np.random.default_rng(0), warm=1, timed_calls=1)
    # Rounds of 2 calls each, GPy first in rounds 0 and 2, tclvm first in 1 and 3.
    runs = [log[i] for i in range(0, len(log), 2)]
    assert runs == ["gpy", "tclvm", "tclvm", "gpy", "gpy", "tclvm", "tclvm", "gpy"]
    assert len(log) == 4 * 2 * 2
    # The cold first call of each run is the warm call, left out: the medians are the steady
    # times (with it, each run's median would be halfway to the cold call's 200 ms); the
    # bounds leave a loaded machine's oversleeping room.
    assert 0.03 <= g < 0.09 and 0.01 <= t < 0.09
    assert len(ratios) == 4 and ratios == sorted(ratios) and all(r > 1.3 for r in ratios)
    # No two calls at the same parameters (GPy's kernel caches would hit).
    for m in (gpy, tcl):
        assert len({x.tobytes() for x in m.seen}) == len(m.seen)
