"""f at the mesher's lattice points, by contracting the tensor grid (float64).

A lattice point is u = (x_a, y_b, z_c) in the cube and q = kappa(u) u (volume_map.to_volume;
kappa = max_i|u_i| / |u| for the ball, 1 for the box). Split f into its homogeneous parts f_e
(f_e(kappa u) = kappa^e f_e(u)):

    f(q) = sum_e kappa^e sum_i x_a^i G_ei(b, c),    G_ei(b, c) = sum_j y_b^j sum_k c_ijk z_c^k
                                                     (the sums over i + j + k = e)

G is tabulated once per bake over the lattice's (b, c) plane by matrix products; per point only
the sum over (e, i) is left (Horner in x inside Horner in kappa: two operations per table), about
a fifth of the work of evaluating the monomials point by point. That sum is the same sequence of
elementwise operations for a block of points and for scattered points, so a point shared by two
blocks, or by a block and the solid's cap, gets the same bits, hence the same sign, from each.
At a singular point of f = 0 (f and grad f vanish to rounding) f is put at 0, or just below it
where f is negative all round the point (zero_signs.py).
"""

import numpy as np

from .polynomial import total_degrees, value_and_gradient
from .volume_map import to_volume
from .zero_signs import signed_zeros

TABLE_BUDGET = 40_000_000  # doubles in the G tables (320 MB) before points are evaluated one by one


class LatticeValues:
    """f(phi(u)) on a Lattice's points; ``tables`` is None where they would pass TABLE_BUDGET
    (then f is evaluated at the points themselves). mirrors: the maps that keep f whose marched
    part is from index N/2 up (mirror.Mirrors), or None; a point is read at its image there."""

    def __init__(self, mono, lattice, mirrors=None):
        self.mono, self.lattice, self.mirrors = np.asarray(mono, float), lattice, mirrors
        d = self.mono.shape[0] - 1
        coords = lattice.u(np.arange(lattice.side))
        columns = [np.ones_like(coords)] + [coords] * d
        self.powers = np.cumprod(np.column_stack(columns), axis=1)  # (side, d + 1): x^e
        self.tables = None
        y, z = (np.repeat(coords, lattice.side), np.tile(coords, lattice.side))  # over (b, c)
        self.plane = (np.maximum(np.abs(y), np.abs(z)), y * y + z * z)
        if _slots(self.mono, lattice.clip) * lattice.side**2 <= TABLE_BUDGET:
            self.tables = _tables(self.mono, lattice.clip, self.powers)

    def blocks(self, lower, shape):
        """f at each block's own lattice points: (K, nx, ny, nz) for lower corners (K, 3)."""
        values = self._blocks(lower, shape)

        def ijk_of(flat):
            k, *ijk = np.unravel_index(flat, values.shape)
            return lower[k] + np.stack(ijk, axis=1)

        values = signed_zeros(values, self.mono, lambda flat: self._q(ijk_of(flat)))
        if self.mirrors is not None and self.mirrors.swap is not None:
            # the marched part's points on the swap's plane c = 0 include a point and its image
            # (a and b swapped): read at the one fold keeps, as every other reader does
            # one call for all the plane's blocks (one per block: Kummer's at N = 256 took 0.026 s, now 0.019)
            a, b, c = self.mirrors.swap
            on = np.flatnonzero(lower[:, c] == self.lattice.n // 2)  # the blocks on the plane
            local = np.stack(np.indices(shape), axis=-1).reshape(-1, 3)
            local = local[local[:, c] == 0]  # a block's points on its face c = 0
            ijk = lower[on][:, None, :] + local[None]
            k, at = np.nonzero(ijk[..., a] < ijk[..., b])
            values[(on[k], *local[at].T)] = self.points(ijk[k, at])
        return values

    def points(self, ijk):
        """f at lattice points given by their indices (M, 3), each read at its image in the
        marched part (mirror.fold)."""
        ijk = np.asarray(ijk) if self.mirrors is None else self.mirrors.fold(np.asarray(ijk))
        if self.tables is None:
            values = self._pointwise(ijk)
        else:
            values = self._sum(ijk[:, 0], ijk[:, 1] * self.lattice.side + ijk[:, 2], (len(ijk),))
        return signed_zeros(values, self.mono, lambda flat: self._q(ijk[flat]))

    def _q(self, ijk):
        return to_volume(self.lattice.u(ijk), self.lattice.clip)

    def _blocks(self, lower, shape):
        index = [lower[:, a, None] + np.arange(shape[a]) for a in range(3)]  # (K, n_a) each
        if self.tables is None:
            ia, ib, ic = index[0][:, :, None, None], index[1][:, None, :, None], index[2][:, None, None, :]
            ijk = np.stack(np.broadcast_arrays(ia, ib, ic), axis=-1)
            return self._pointwise(ijk.reshape(-1, 3)).reshape(ijk.shape[:-1])
        # Laid out (nx, K, ny * nz): a table's values (K, ny * nz) then broadcast over the first
        # axis, the one numpy's loops handle at full speed (over a short last axis, or with a
        # stride-0 operand inside, they are several times slower: measured).
        k, nx = len(lower), shape[0]
        bc = (index[1][:, :, None] * self.lattice.side + index[2][:, None, :]).reshape(k, -1)
        full = (nx, k, bc.shape[1])
        values = self._sum(index[0].T[:, :, None], bc, full)
        return values.reshape(nx, k, shape[1], shape[2]).transpose(1, 0, 2, 3).copy()

    def _sum(self, ia, bc, shape):
        """sum_e kappa^e sum_i x^i G_ei(b, c) by Horner in x (inner) and kappa (outer): ia
        (broadcast to shape: a block's is (nx, K, 1)) indexes x, bc the flattened (b, c) plane
        (broadcast to shape from the left). Powers of x come from one table, looked up where ia
        is and then spread (a copy, several times faster than looking up every point), x^gap and
        kappa^gap skipping the missing powers; the operations are in place, in the same order
        for every layout."""
        p = self.powers
        x_power = {}

        def xp(n):
            if n not in x_power:
                x_power[n] = np.broadcast_to(p[ia, n], shape).copy()  # x^n where ia is, then spread
            return x_power[n]

        kappa_power = {}

        def kp(n):
            # each power from the one below, in a loop: a closure that calls itself is a reference
            # cycle, and its powers (a chunk's size each) stayed until the cyclic collector ran,
            # 0.5 GB of them during Sarti's projection at N = 512
            for k in range(2, n + 1):
                if k not in kappa_power:
                    kappa_power[k] = kappa_power[k - 1] * kappa_power[1]
            return kappa_power[n]

        if self.lattice.clip != "box":
            # kappa = max(|x|, max(|y|, |z|)) / sqrt(x^2 + (y^2 + z^2)), the (b, c) parts tabulated
            peak, square = self.plane
            x = xp(1)
            top = np.maximum(np.abs(x), peak[bc])
            norm = x * x
            norm += square[bc]
            np.sqrt(norm, out=norm)
            top /= np.maximum(norm, 1e-300)  # at the centre (u = 0) kappa is 0, phi(0) = 0
            kappa_power[1] = top
        total, last_e = None, 0
        for e, rows in self.tables:
            inner, last_i = None, 0
            for i, table in rows:
                if inner is None:
                    inner = np.empty(shape)
                    inner[...] = table[bc]
                else:
                    inner *= xp(last_i - i)
                    inner += table[bc]
                last_i = i
            if last_i:
                inner *= xp(last_i)
            if total is None:
                total = inner
            else:
                total *= kp(last_e - e)
                total += inner
            last_e = e
        if last_e:
            total *= kp(last_e)
        return total

    def _pointwise(self, ijk):
        return value_and_gradient(self.mono, self._q(ijk), False)[0]


def _parts(mono, clip):
    """Per homogeneous degree e (descending; one part for the box, where kappa = 1), the
    coefficient arrays c_ijk of that part."""
    d = mono.shape[0] - 1
    if clip == "box":
        return [(0, mono)]
    degree = total_degrees(d + 1)
    return [(e, np.where(degree == e, mono, 0.0)) for e in range(d, -1, -1) if np.any(mono[degree == e])]


def _slots(mono, clip):
    return sum(len(np.unique(np.nonzero(c)[0])) for _, c in _parts(mono, clip))


def _tables(mono, clip, powers):
    """[(e, [(i, G_ei (side * side,) over (b, c)), ...] with i descending), ...] with e descending."""
    out = []
    for e, c in _parts(mono, clip):
        rows = [(int(i), (powers @ c[i] @ powers.T).ravel()) for i in np.unique(np.nonzero(c)[0])[::-1]]
        out.append((e, rows))
    return out
