"""Comparing a depth map with the float64 reference: the measures tests and bench share."""

from dataclasses import dataclass

import numpy as np

DEPTH_TOLERANCE = 1e-3  # in units of R: a hit farther off than this from float64 is wrong
WRONG_SHARE = 0.005  # of the rays entering the volume: what an accuracy test allows
TAIL_DEPTH = 1e-3  # in units of R (relative to the distance for close-ups): the depth error
# allowed at the tail's quantile: p99.9 from 5000 common hits on (128^2 and up), p99 below that
# (at 48^2, ~1000 hits, p99.9 is the single worst pixel, which the wrong share already counts)
TAIL_HITS = 5000


@dataclass(frozen=True)
class Verdict:
    """How a depth map compares with the float64 reference, over the rays that enter the volume
    (the only ones that can hit) and whose answer float32 can be sure of (not ambiguous)."""

    rays: int  # rays judged
    wrong: int  # of them: hit/miss differs, or the depth is off by more than the tolerance
    hit_miss: int  # of them: hit/miss alone differs
    common: int  # of them: hits in both
    tail: float  # depth error of common hits at p99.9 (p99 under TAIL_HITS), in R (or relative)

    @property
    def wrong_share(self):
        return self.wrong / max(self.rays, 1)

    def passes(self, share=WRONG_SHARE, tail=TAIL_DEPTH):
        return self.rays > 0 and self.wrong_share <= share and self.tail <= tail

    def __str__(self):
        q = "p99.9" if self.common >= TAIL_HITS else "p99"
        return (
            f"{self.wrong}/{self.rays} entering rays wrong ({self.hit_miss} hit/miss), "
            f"{q} depth error {self.tail:.2e} over {self.common} common hits"
        )


def _measured(depth, ref, radius, relative):
    """The judged rays (entering, not ambiguous), the depth map's hits, the common hits among
    the judged, and the depth error there (NaN elsewhere, and everywhere without a radius)."""
    judged = ref.entering & ~ref.ambiguous
    hit = np.isfinite(depth)
    both = judged & hit & ref.hit
    error = np.full(np.shape(depth), np.nan)
    if radius is not None:
        scale = np.abs(ref.depth[both]) if relative else radius
        error[both] = np.abs(depth[both] - ref.depth[both]) / scale
    return judged, hit, both, error


def wrong_pixels(depth, ref, radius=None, tolerance=DEPTH_TOLERANCE, relative=False):
    """The one accuracy measure, per pixel: judged (entering, not ambiguous) and hit/miss differs
    from the reference, or the depth differs by more than tolerance * R (relative=True: times the
    reference distance, for close-ups). radius None: hit/miss alone (the bench's older measure)."""
    judged, hit, both, error = _measured(depth, ref, radius, relative)
    return judged & (hit != ref.hit) | both & (error > tolerance)


def judge(depth, ref, radius, tolerance=DEPTH_TOLERANCE, relative=False):
    """wrong_pixels counted over the judged rays, with the depth error's tail (Verdict)."""
    judged, hit, both, error = _measured(depth, ref, radius, relative)
    hit_miss = judged & (hit != ref.hit)
    wrong = hit_miss | both & (error > tolerance)
    common = error[both]
    q = 0.999 if common.size >= TAIL_HITS else 0.99
    tail = float(np.quantile(common, q)) if common.size else 0.0
    count = np.count_nonzero
    return Verdict(int(count(judged)), int(count(wrong)), int(count(hit_miss)), common.size, tail)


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
