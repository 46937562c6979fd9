"""Decoded.evaluate releases the GIL and is safe from many threads at once."""

import ctypes
import threading
import time

import numpy as np

import csrbf
from conftest import torus


def longest_stall(work) -> tuple:
    """Runs work() on a thread while this thread spins in Python; returns the
    longest gap between two spins and how long work() took. A call that holds
    the GIL stalls the spinning thread for about its whole duration."""
    done = threading.Event()
    took = []

    def worker():
        start = time.perf_counter()
        work()
        took.append(time.perf_counter() - start)
        done.set()

    thread = threading.Thread(target=worker)
    stamps = [time.perf_counter()]  # a stall may start as soon as the thread does
    thread.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
    stamps.append(time.perf_counter())
    thread.join()
    return float(np.diff(stamps).max()), took[0]


def test_evaluate_releases_the_gil():
    p, n = torus(4000)
    d = csrbf.decode(csrbf.encode(p, n, points_kept=1000))
    queries = np.random.default_rng(1).uniform(-1.4, 1.4, (200_000, 3))
    start = time.perf_counter()
    d.evaluate(queries)
    once = time.perf_counter() - start
    # Enough queries for a call of about a second.
    queries = np.tile(queries, (max(1, int(np.ceil(1.0 / once))), 1))

    # The method can tell: a C call made through ctypes.PyDLL keeps the GIL.
    held_gap, held_duration = longest_stall(lambda: ctypes.PyDLL(None).usleep(300_000))
    assert held_gap > 0.5 * held_duration

    gap, duration = longest_stall(lambda: d.evaluate(queries))
    assert duration > 0.5
    assert gap < 0.25 * duration, f"main thread stalled {gap:.3f} s of {duration:.3f} s"


def test_concurrent_evaluations_agree():
    p, n = torus(3000)
    d = csrbf.decode(csrbf.encode(p, n, points_kept=800))
    queries = np.random.default_rng(2).uniform(-1.4, 1.4, (40_000, 3))
    expected_values, expected_gradients = d.evaluate(queries)
    results = [None] * 8

    def run(k):
        results[k] = d.evaluate(queries[k::8], threads=1 + k % 3)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k, (values, gradients) in enumerate(results):
        assert np.array_equal(values, expected_values[k::8])
        assert np.array_equal(gradients, expected_gradients[k::8])
