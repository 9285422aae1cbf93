"""Simulations kept for reuse: a model's arrays and its static equilibrium, built once per process
(and thread) and reset to rest between runs. The API's ``run`` and the studies' cases take their
simulations from here, so a second run of the same occupant, seat and options only integrates."""
from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable

from .simulation import Simulation

#: simulations kept per process, least recently used out
SIZE = 64
_cache: "OrderedDict[tuple, Simulation]" = OrderedDict()
_lock = threading.Lock()


def cached_simulation(key: tuple, make: Callable[[], Simulation]) -> Simulation:
    """The simulation of ``key`` at rest: the kept one, reset, or ``make()``'s, kept. ``key`` must
    name every input of the model and its step; each thread has its own simulations."""
    key = (threading.get_ident(), *key)
    with _lock:
        sim = _cache.get(key)
        if sim is not None:
            _cache.move_to_end(key)
    if sim is not None:
        sim.reset()
        return sim
    sim = make()
    with _lock:
        _cache[key] = sim
        while len(_cache) > SIZE:
            _cache.popitem(last=False)
    return sim


def clear() -> None:
    """Forget every kept simulation."""
    with _lock:
        _cache.clear()
