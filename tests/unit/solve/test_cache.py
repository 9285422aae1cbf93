"""Simulations kept for reuse (``solve/cache.py``): a second run of the same inputs only integrates,
gives the same result bit for bit, and any changed input builds its own model."""
import threading

import numpy as np

from lumbar_fmu.experiments.potted import sacral_displacement
from lumbar_fmu.experiments.seated import run
from lumbar_fmu.solve import cache


def test_a_repeated_run_is_served_from_the_cache_and_is_identical():
    cache.clear()
    a = run("halfsine:10g:60ms", duration=0.1)
    assert len(cache._cache) == 1
    b = run("halfsine:10g:60ms", duration=0.1)
    assert len(cache._cache) == 1
    assert np.array_equal(a.rec, b.rec) and np.array_equal(a.track, b.track)
    assert a.rec is not b.rec  # each result owns its histories
    # a different pulse reuses the model; a different option does not
    c = run("halfsine:12g:60ms", duration=0.1)
    assert len(cache._cache) == 1 and c.t12l1_peak > a.t12l1_peak
    for kw in ({"activation": "tensed"}, {"gravity": 9.0}, {"seat": "cushion"}, {"subject": "F50"}):
        r = run("halfsine:10g:60ms", duration=0.1, **kw)
        assert r.t12l1_peak != a.t12l1_peak, kw
    assert len(cache._cache) == 5


def test_each_thread_has_its_own_simulation():
    cache.clear()
    ref = sacral_displacement("subfailure", activation="relaxed")
    out = []
    both = threading.Barrier(2)  # alive at the same time: two distinct threads

    def one():
        both.wait()
        out.append(sacral_displacement("subfailure", activation="relaxed"))
        both.wait()

    threads = [threading.Thread(target=one) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(out) == 2 and all(np.array_equal(r.rec, ref.rec) for r in out)
    assert len(cache._cache) == 3  # one per thread


def test_the_integrator_leaves_other_threads_running():
    # ``advance`` runs without the GIL: a study's worker thread does not stop its process's other
    # threads (Dask's event loop) while it integrates. The main thread's longest pause while a
    # 0.4 s integration runs: with the GIL held it would be the whole integration
    import time

    from lumbar_fmu.model.occupant import Occupant
    from lumbar_fmu.solve.simulation import Simulation

    sim = Simulation(Occupant("M50", "relaxed").model("seated"))
    ain = np.zeros((1, 2))
    sim.advance(ain, n_steps=10)
    go, done = threading.Event(), threading.Event()
    span = []

    def integrate():
        go.wait()  # once this thread is watched
        t = time.perf_counter()
        sim.advance(ain, n_steps=400_000)
        span.append(time.perf_counter() - t)
        done.set()

    worker = threading.Thread(target=integrate)
    worker.start()
    last, gap = time.perf_counter(), 0.0
    go.set()
    while not done.is_set():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    worker.join()
    assert span[0] > 0.2 and gap < 0.25 * span[0], (gap, span)
