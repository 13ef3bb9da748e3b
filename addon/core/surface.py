"""A surface ready to draw: equation, parameters and view volume, expanded and converted."""

from dataclasses import dataclass, field

import numpy as np

from .bernstein import barycentric_matrix, enclosing_tetrahedron, monomial_to_bernstein
from .parser import EquationError
from .polynomial import expand

CLIPS = ("sphere", "box")


@dataclass
class Surface:
    equation: str
    params: dict = field(default_factory=dict)
    radius: float = 1.0
    clip: str = "sphere"

    monomials: np.ndarray = None  # given instead of expanding the equation (edited coefficients)

    def __post_init__(self):
        self.clip = str(self.clip).lower()
        if self.clip not in CLIPS:
            raise EquationError(f"clip must be one of {', '.join(CLIPS)}, not {self.clip!r}")
        if not (isinstance(self.radius, (int, float)) and 0 < self.radius < 1e30):
            raise EquationError(f"radius must be a positive number, not {self.radius!r}")
        if self.monomials is None:
            self.monomials = expand(self.equation, self.params).to_array()
        self.monomials = _trim(np.asarray(self.monomials, float))
        self.degree = self.monomials.shape[0] - 1
        if not np.all(np.isfinite(self.monomials)):
            raise EquationError("coefficients must be finite")
        if self.degree < 1:
            raise EquationError("the polynomial is constant: it has no zero set")

    def normalized_monomials(self):
        """Monomials of f(R q): the volume becomes the unit sphere or cube in q."""
        d = self.degree
        i, j, k = np.indices((d + 1,) * 3)
        return self.monomials * float(self.radius) ** (i + j + k)

    def bernstein(self):
        """Bernstein coefficients over the enclosing tetrahedron in q = p / R, max |b| = 1.

        Scaling f by a positive constant keeps its zero set and sign, and keeps float32 on the
        GPU far from overflow whatever R and the coefficients are.
        """
        cached = getattr(self, "_bernstein", None)
        if cached is not None and cached[0] == (self.clip, self.radius):
            return cached[1]
        verts = enclosing_tetrahedron(1.0, self.clip)
        b = monomial_to_bernstein(self.normalized_monomials(), verts, self.degree)
        peak = np.max(np.abs(b))
        b = b / peak if peak > 0 else b
        self._bernstein = ((self.clip, self.radius), b)
        return b

    def barycentric_matrix(self):
        """M (4, 4): beta = M @ (q, 1) in normalized coordinates q = p / R."""
        return barycentric_matrix(enclosing_tetrahedron(1.0, self.clip))


def _trim(c):
    """Drop trailing all-zero total degrees of a dense monomial array."""
    i, j, k = np.indices(c.shape)
    total = i + j + k
    nonzero = total[c != 0]
    d = int(nonzero.max()) if nonzero.size else 0
    out = np.zeros((d + 1,) * 3)
    n = min(d + 1, c.shape[0])
    out[:n, :n, :n] = np.where(total[:n, :n, :n] <= d, c[:n, :n, :n], 0.0)
    return out


def packed_coefficients(b):
    """Bernstein coefficients in the generator's order: a1, then a2, then a3 (a4 implied)."""
    d = b.shape[0] - 1
    return np.array([b[a1, a2, a3] for a1, a2, a3 in bernstein_indices(d)])


def bernstein_indices(d):
    return [(a1, a2, a3) for a1 in range(d + 1) for a2 in range(d + 1 - a1) for a3 in range(d + 1 - a1 - a2)]
