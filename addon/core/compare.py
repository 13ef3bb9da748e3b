"""Comparing a depth map with the float64 reference: the measures tests and bench share."""

import numpy as np


def isolated_wrong(wrong):
    """Wrong pixels all of whose 8 neighbours are right: the "white dots"."""
    padded = np.pad(wrong, 1)
    neighbours = sum(
        np.roll(np.roll(padded, di, 0), dj, 1)[1:-1, 1:-1]
        for di in (-1, 0, 1)
        for dj in (-1, 0, 1)
        if di or dj
    )
    return int(np.sum(wrong & (neighbours == 0)))


def wrong_pixels(depth, ref):
    """Non-ambiguous pixels where hit/miss differs from the reference."""
    return (np.isfinite(depth) != ref.hit) & ~ref.ambiguous
