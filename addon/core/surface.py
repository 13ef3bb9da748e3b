"""A surface ready to draw: equation, parameters and view volume, expanded and converted."""

from dataclasses import dataclass, field

import numpy as np

from .bernstein import (
    COLLOCATION_MAX_DEGREE,
    barycentric_matrix,
    cube_tetrahedra,
    enclosing_tetrahedron,
    monomial_to_bernstein,
    monomials_to_bernstein_many,
    packed_index,
)
from .fan import fan_tetrahedra, frame
from .multiplicity import check_square_free
from .parser import EquationError
from .polynomial import evaluate, expand, total_degrees

CLIPS = ("sphere", "box")
DOMAINS = ("tetrahedron", "cube", "fan")  # the seed's one enclosing tetrahedron, the cube's five, the fan
SINGLE_TETRAHEDRON_LIMIT = 200.0
FAN_MAX_DEGREE = COLLOCATION_MAX_DEGREE  # fan blocks are converted per view: fast conversion only
FAN_CACHE = 8  # views whose fan blocks are kept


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
        check_square_free(self.monomials, self.radius)

    def normalized_monomials(self):
        """Monomials of f(R q): the volume becomes the unit sphere or cube in q."""
        return self.monomials * float(self.radius) ** total_degrees(self.degree + 1)

    def memo(self, name, compute):
        """compute() once per (name, clip, radius): clip and radius may be changed in place."""
        cache = self.__dict__.setdefault("_memo", {})
        key = (name, self.clip, self.radius)
        if key not in cache:
            cache[key] = compute()
        return cache[key]

    def amplification(self):
        """max |b| over the enclosing tetrahedron / max |f| in the volume (sampled): how much
        larger the seed's Bernstein coefficients are than the values float32 must resolve."""

        def compute():
            q = np.random.default_rng(7).uniform(-1, 1, (4000, 3))
            if self.clip == "sphere":
                q = q[np.sum(q * q, axis=1) <= 1]
            peak_f = float(np.max(np.abs(evaluate(self.normalized_monomials(), q))))
            return self._blocks("tetrahedron")[1] / peak_f if peak_f > 0 else np.inf

        return self.memo("amplification", compute)

    def best_domain(self):
        """One tetrahedron while it costs float32 little (amplification x degree <= 200, about
        two of its seven digits); else, in a sphere, the fan through the eye (one blossom a
        ray, coefficients converted per view); else the cube's five (2-3 blossoms a ray)."""
        if self.amplification() * self.degree <= SINGLE_TETRAHEDRON_LIMIT:
            return "tetrahedron"
        return "fan" if self.clip == "sphere" and self.degree <= FAN_MAX_DEGREE else "cube"

    def fan_blocks(self, axis):
        """(vertices, Bernstein blocks, equator frame (u, v)) of the fan around axis, scaled
        like the cube's blocks (a view-independent scale); the last FAN_CACHE axes are kept."""
        return self._fan_view(axis)[:3]

    def fan_memo(self, axis, name, compute):
        """compute() once per fan axis and name, kept and dropped with that axis's blocks."""
        derived = self._fan_view(axis)[3]
        if name not in derived:
            derived[name] = compute()
        return derived[name]

    def _fan_view(self, axis):
        cache = self.memo("fan blocks", dict)
        key = tuple(np.round(np.asarray(axis, float) / np.linalg.norm(axis), 12))
        if key not in cache:
            while len(cache) >= FAN_CACHE:
                cache.pop(next(iter(cache)))
            tets = fan_tetrahedra(key)
            blocks = monomials_to_bernstein_many(self.normalized_monomials(), tets, self.degree)
            peak = self.cube_peak()
            cache[key] = (tets, blocks / peak if peak > 0 else blocks, frame(key)[:2], {})
        return cache[key]

    def cube_peak(self):
        """Largest |b| on the cube's five: the scale the fan's and cube's blocks share."""
        return self._blocks("cube")[1]

    def domain_tetrahedra(self, domain="tetrahedron"):
        """Vertices (n, 4, 3) in q of the tetrahedra the Bernstein form lives on."""
        if domain == "cube":
            return cube_tetrahedra()
        if domain == "fan":
            raise ValueError("the fan depends on the view: use fan_blocks(axis)")
        return enclosing_tetrahedron(1.0, self.clip)[None]

    def _blocks(self, domain):
        """(Bernstein coefficients on each tetrahedron of the domain, their largest |b|)."""

        def compute():
            mono = self.normalized_monomials()
            blocks = [monomial_to_bernstein(mono, t, self.degree) for t in self.domain_tetrahedra(domain)]
            return blocks, max(float(np.max(np.abs(b))) for b in blocks)

        return self.memo(("blocks", domain), compute)

    def bernstein_blocks(self, domain="tetrahedron"):
        """Bernstein coefficients on each tetrahedron of the domain, one common scale so that
        max |b| = 1 (a positive factor keeps the zero set and keeps float32 far from overflow,
        whatever R and the coefficients are)."""

        def compute():
            blocks, peak = self._blocks(domain)
            return [b / peak if peak > 0 else b for b in blocks]

        return self.memo(("normalized blocks", domain), compute)

    def typical_gradient(self, domain="tetrahedron"):
        """Median |grad f| in q over the volume, in the units of bernstein_blocks(domain): what
        "small" means for the singular glow."""

        def compute():
            q = np.random.default_rng(3).uniform(-1, 1, (2000, 3))
            mono, h = self.normalized_monomials(), 1e-6
            grad = [(evaluate(mono, q + h * e) - evaluate(mono, q - h * e)) / (2 * h) for e in np.eye(3)]
            return float(np.median(np.linalg.norm(grad, axis=0)))

        peak = self._blocks(domain)[1]
        return self.memo("typical gradient", compute) / (peak if peak > 0 else 1.0)

    def bernstein(self):
        """Bernstein coefficients over the enclosing tetrahedron in q = p / R."""
        return self.bernstein_blocks("tetrahedron")[0]

    def barycentric_matrices(self, domain="tetrahedron"):
        """M (n, 4, 4): beta = M @ (q, 1) in normalized coordinates q = p / R."""
        return np.array([barycentric_matrix(t) for t in self.domain_tetrahedra(domain)])

    def barycentric_matrix(self):
        return self.barycentric_matrices("tetrahedron")[0]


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
    idx = packed_index(b.shape[0] - 1)
    return b[idx[:, 0], idx[:, 1], idx[:, 2]]
