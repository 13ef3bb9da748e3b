"""Which triangles meet at each vertex of a triangle list, the index ranges that read them, and
the connected parts of a graph given by its pairs."""

import numpy as np


def ranges(lo, count):
    """The indices lo[0] .. lo[0] + count[0] - 1, lo[1] .., concatenated."""
    return np.repeat(lo - np.cumsum(count) + count, count) + np.arange(count.sum())


def any_corner(mark, triangles):
    """(T,) bool: the triangles (T, 3) with a corner where mark (V,) bool is set, by one gather
    of every corner (a gather per column was 1.4 times as long: 1M triangles, a scratch run)."""
    m = np.take(mark, triangles)
    return m[:, 0] | m[:, 1] | m[:, 2]


def marked_corners(mark, triangles):
    """(T,) uint8: how many of each triangle's corners are set in mark (V,) bool (any_corner's
    gather; 2.5 times as fast as a gather per column)."""
    m = np.take(mark, triangles).view(np.uint8)
    return m[:, 0] + m[:, 1] + m[:, 2]


def incidence(triangles, count):
    """Each vertex's triangles, tri_of[starts[v]:starts[v + 1]] (in the triangles' order), of
    count vertices."""
    corners = triangles.ravel()
    order = np.argsort(corners, kind="stable")
    starts = np.concatenate([[0], np.cumsum(np.bincount(corners, minlength=count))])
    return order // 3, starts


def components(count, a, b):
    """Each of count nodes' label (count,): the least node of its connected part, nodes a[i] and
    b[i] joined (labels spread along the pairs, each to the least, until they settle)."""
    labels = np.arange(count)
    while True:
        low = np.minimum(labels[a], labels[b])
        new = labels.copy()
        np.minimum.at(new, a, low)
        np.minimum.at(new, b, low)
        new = new[new]
        if np.array_equal(new, labels):
            return labels
        labels = new
