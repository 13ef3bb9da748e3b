"""Splitting a numpy computation over the CPU's cores: numpy's array loops release the GIL, so
threads run them side by side (no processes, nothing to pickle; also inside Blender)."""

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

WORKERS = max(1, min(8, os.cpu_count() or 1))
_POOL = []


def pool():
    """The shared executor; a task running on it must not wait for other tasks on it."""
    if not _POOL:
        _POOL.append(ThreadPoolExecutor(WORKERS, thread_name_prefix="algebraic_surfaces"))
    return _POOL[0]


def split_rows(func, *arrays, minimum=20_000):
    """func(*parts) over row ranges of the arrays (one per worker), results concatenated along
    axis 0 (each result an array, or a tuple of arrays)."""
    n = len(arrays[0])
    parts = min(WORKERS, max(1, n // minimum))
    if parts == 1:
        return func(*arrays)
    bounds = np.linspace(0, n, parts + 1).astype(int)
    jobs = [
        pool().submit(func, *(a[lo:hi] for a in arrays))
        for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)
    ]
    results = [job.result() for job in jobs]
    if isinstance(results[0], tuple):
        return tuple(np.concatenate(r) for r in zip(*results, strict=True))
    return np.concatenate(results)
