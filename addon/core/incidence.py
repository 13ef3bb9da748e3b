"""Which triangles meet at each vertex of a triangle list, and the index ranges that read them."""

import numpy as np


def ranges(lo, count):
    """The indices lo[0] .. lo[0] + count[0] - 1, lo[1] .., concatenated."""
    return np.repeat(lo - np.cumsum(count) + count, count) + np.arange(count.sum())


def incidence(triangles, count):
    """Each vertex's triangles, tri_of[starts[v]:starts[v + 1]] (in the triangles' order), of
    count vertices."""
    corners = triangles.ravel()
    order = np.argsort(corners, kind="stable")
    starts = np.concatenate([[0], np.cumsum(np.bincount(corners, minlength=count))])
    return order // 3, starts
