"""A check shared by the tests: a call into the library releases the GIL while it runs."""

import threading
import time


def longest_pause_fraction(call):
    """Runs call() in a thread while this thread counts; returns the longest gap between two
    counts inside the call, as a fraction of the call's duration. Holding the GIL, the call
    would stop this thread for as long as it runs in C++ (a fraction near 1); released,
    this thread keeps running (a small fraction)."""
    window, ticks = [], []

    def timed():
        window.append(time.perf_counter())
        call()
        window.append(time.perf_counter())

    worker = threading.Thread(target=timed)
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    start, end = window
    inside = [start] + [t for t in ticks if start < t < end] + [end]
    return max(later - earlier for earlier, later in zip(inside, inside[1:])) / (end - start)
