"""The linear symmetries of f about the volume's centre: maps A with f(A p) = f(p).

The record surfaces are symmetric (Endrass's octic under the dihedral group of the octagon and
z -> -z, 32 maps; the Labs septic under the heptagon's, 14; Chmutov's under the cube's, 48), and
the image of a singular point under a symmetry is a singular point: where the lattice hides one
of an orbit from the search (Endrass's four flat cones at 0.18 R at N = 64 and 96, whose seeds
lie three cells off), its found partners give its place (node_search.find_singular).

The maps tried: rotations about each axis by 2 pi / k (k = 2 .. 12), alone and followed by the
reflection across the plane they turn, the reflections in the coordinate planes, and the swaps
and the cycle of the coordinates; those that keep f are closed into the group they generate.
f is compared at SAMPLES points of the unit ball (a fixed draw), all maps in one evaluation, to
TOLERANCE of the size of its terms there: rounding leaves a symmetry's ~1e-16, a map that is
none changes f by about its size.
"""

import numpy as np

from .polynomial import value_and_gradient
from .singular import term_size

SAMPLES, TOLERANCE = 24, 1e-10
MAX_GROUP = 240  # maps at most (the icosahedral group with reflections has 120)


def symmetries(mono):
    """(G, 3, 3): the group of maps tried (module docstring) that keep f (monomials mono in the
    volume's unit coordinates), the identity left out."""
    p, candidates = _samples(), _candidates()
    images = np.concatenate([p[None], np.einsum("cij,pj->cpi", candidates, p)]).reshape(-1, 3)
    f = value_and_gradient(mono, images, False)[0].reshape(-1, len(p))  # all in one evaluation
    size = term_size(mono, images).reshape(-1, len(p))
    kept = np.all(np.abs(f[1:] - f[0]) <= TOLERANCE * np.maximum(size[1:], size[0]), axis=1)
    return _closure(candidates[kept])[1:]


def _samples():
    rng = np.random.default_rng(20261218)
    p = rng.normal(size=(SAMPLES, 3))
    return p * (rng.random(SAMPLES) ** (1 / 3) / np.linalg.norm(p, axis=1))[:, None]


def _candidates():
    """Rotations about the axes, the same followed by the reflection across their own plane
    (Kummer's quartic keeps z -> -z only with a quarter turn about z), reflections in the
    coordinate planes, and the coordinates' swaps and cycle."""
    out = []
    for axis in range(3):
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        reflection = np.eye(3)
        reflection[axis, axis] = -1.0
        for k in range(2, 13):
            c, s = np.cos(2 * np.pi / k), np.sin(2 * np.pi / k)
            m = np.eye(3)
            m[i, i], m[j, j], m[i, j], m[j, i] = c, c, -s, s
            out += [m, reflection @ m]
        out.append(reflection)
    out += [np.eye(3)[order] for order in ([1, 0, 2], [0, 2, 1], [2, 1, 0], [1, 2, 0])]
    return np.array(out)


def _closure(generators):
    """The identity first, then every product of the generators (to rounding), MAX_GROUP at most."""
    maps, seen = [np.eye(3)], {_key(np.eye(3))}
    frontier = [np.eye(3)]
    while frontier and len(maps) < MAX_GROUP:
        grown = []
        for a in frontier:
            for g in generators:
                m = g @ a
                if _key(m) not in seen and len(maps) < MAX_GROUP:
                    seen.add(_key(m))
                    maps.append(m)
                    grown.append(m)
        frontier = grown
    return np.array(maps)


def _key(m):
    return tuple(np.round(m, 9).ravel() + 0.0)  # + 0.0: -0.0 and 0.0 one key
