"""Expansion of a parsed equation into monomial coefficients of x^i y^j z^k.

Coefficients stay exact (int/Fraction) while every constant involved is rational and become
float64 as soon as an irrational constant (sqrt, pi, a float parameter value, ...) enters.
Before expanding, the degree is bounded and the cost of every product is estimated, so a
pathological input is refused without doing the work.
"""

import math
from fractions import Fraction

import numpy as np

from .parser import (
    CONSTANTS,
    FUNCTIONS,
    MAX_DEGREE,
    MAX_EXPONENT,
    VARIABLES,
    Binary,
    Call,
    EquationError,
    Name,
    Num,
    Unary,
    names_in,
    parse,
)

# Rough count of coefficient multiplications we accept for one expansion (a few seconds).
MAX_EXPANSION_COST = 3_000_000


def _children(node):
    if isinstance(node, Binary):
        return (node.left, node.right)
    if isinstance(node, (Unary, Call)):
        return (node.arg,)
    return ()


def fold(tree, visit):
    """Post-order fold without recursion (left-deep sums of thousands of terms are fine)."""
    results = {}
    stack = [(tree, False)]
    while stack:
        node, ready = stack.pop()
        if ready:
            results[id(node)] = visit(node, [results.pop(id(c)) for c in _children(node)])
        else:
            stack.append((node, True))
            stack.extend((c, False) for c in reversed(_children(node)))
    return results[id(tree)]


def _n_monomials(degree):
    return math.comb(degree + 3, 3)


class Poly:
    """Sparse trivariate polynomial {(i, j, k): coefficient}."""

    __slots__ = ("terms",)

    def __init__(self, terms=None):
        self.terms = {m: c for m, c in (terms or {}).items() if c != 0}

    @classmethod
    def constant(cls, value):
        return cls({(0, 0, 0): value})

    @classmethod
    def variable(cls, index):
        exps = [0, 0, 0]
        exps[index] = 1
        return cls({tuple(exps): 1})

    @property
    def degree(self):
        return max((sum(m) for m in self.terms), default=-1)

    def __add__(self, other):
        terms = dict(self.terms)
        for m, c in other.terms.items():
            terms[m] = terms.get(m, 0) + c
        return Poly(terms)

    def __neg__(self):
        return Poly({m: -c for m, c in self.terms.items()})

    def __sub__(self, other):
        return self + (-other)

    def scale(self, factor):
        return Poly({m: c * factor for m, c in self.terms.items()})

    def __mul__(self, other):
        terms = {}
        for (a, b, c), u in self.terms.items():
            for (i, j, k), v in other.terms.items():
                key = (a + i, b + j, c + k)
                terms[key] = terms.get(key, 0) + u * v
        return Poly(terms)

    def __pow__(self, n):
        result, base = Poly.constant(1), self
        while n:
            if n & 1:
                result = result * base
            n >>= 1
            if n:
                base = base * base
        return result

    def is_exact(self):
        return all(isinstance(c, (int, Fraction)) for c in self.terms.values())

    def to_array(self):
        """Dense float64 array a[i, j, k] of shape (d+1,)*3 for total degree d."""
        d = max(self.degree, 0)
        arr = np.zeros((d + 1,) * 3)
        for (i, j, k), c in self.terms.items():
            arr[i, j, k] = float(c)
        return arr


def _is_constant(value):
    return not isinstance(value, Poly)


def _as_poly(value):
    return value if isinstance(value, Poly) else Poly.constant(value)


class _Checker:
    """(degree bound, term-count bound) of each node and the cost of the products, before any
    expansion; a product of polynomials with m and n terms costs m * n coefficient products."""

    def __init__(self, params):
        self.params = params
        self.cost = 0

    def __call__(self, node, kids):
        if isinstance(node, Num):
            return 0, 1
        if isinstance(node, Name):
            if node.name in VARIABLES:
                return 1, 1
            if node.name not in CONSTANTS and node.name not in self.params:
                raise EquationError(f"unknown parameter {node.name!r}", node.col)
            return 0, 1
        if isinstance(node, Call):
            if kids[0][0] > 0:
                raise EquationError(f"{node.func}() of an expression containing x, y or z", node.col)
            return 0, 1
        if isinstance(node, Unary):
            return kids[0]
        (dl, nl), (dr, nr) = kids
        if node.op in "+-":
            degree = max(dl, dr)
            return degree, min(nl + nr, _n_monomials(degree))
        if node.op == "*":
            return self._product(dl, nl, dr, nr, node.col)
        if node.op == "/":
            if dr > 0:
                raise EquationError("division by an expression containing x, y or z", node.col)
            return dl, nl
        if dr > 0:
            raise EquationError("exponent containing x, y or z", node.col)
        n = _constant_exponent(node.right, node.col)
        if dl * n > MAX_DEGREE:
            raise EquationError(f"degree {dl * n} exceeds the maximum {MAX_DEGREE}", node.col)
        # Binary powering: squarings of the base, and products into the result.
        result, base = (0, 1), (dl, nl)
        while n:
            if n & 1:
                result = self._product(*result, *base, node.col)
            n >>= 1
            if n:
                base = self._product(*base, *base, node.col)
        return result

    def _product(self, da, na, db, nb, col):
        if da + db > MAX_DEGREE:
            raise EquationError(f"degree {da + db} exceeds the maximum {MAX_DEGREE}", col)
        self.cost += na * nb
        if self.cost > MAX_EXPANSION_COST:
            raise EquationError("equation too complex to expand (too many large products)", col)
        return da + db, min(na * nb, _n_monomials(da + db))


def _constant_exponent(node, col):
    value = fold(node, _ConstEval({}))
    if isinstance(value, Poly):
        raise EquationError("exponent containing x, y or z", col)
    if isinstance(value, float):
        if not math.isfinite(value) or abs(value - round(value)) > 1e-9:
            raise EquationError(f"exponent {value:g} is not an integer", col)
        value = int(round(value))
    if isinstance(value, Fraction):
        if value.denominator != 1:
            raise EquationError(f"exponent {value} is not an integer", col)
        value = int(value)
    if value < 0:
        raise EquationError(f"negative exponent {value}", col)
    if value > MAX_EXPONENT:
        raise EquationError(f"exponent {value} larger than {MAX_EXPONENT}", col)
    return value


class _ConstEval:
    """Evaluates a node to a number, or to a Poly when it contains x, y or z."""

    def __init__(self, params):
        self.params = params

    def __call__(self, node, kids):
        if isinstance(node, Num):
            return node.value
        if isinstance(node, Name):
            if node.name in VARIABLES:
                return Poly.variable(VARIABLES.index(node.name))
            if node.name in CONSTANTS:
                return CONSTANTS[node.name]
            if node.name not in self.params:
                raise EquationError(f"unknown parameter {node.name!r}", node.col)
            return self.params[node.name]
        if isinstance(node, Call):
            return _call(node, kids[0])
        if isinstance(node, Unary):
            return -kids[0] if node.op == "-" else kids[0]
        return _constant_if_possible(_binary(node, *kids))


def _constant_if_possible(value):
    """A polynomial without x, y, z (x^0, x-x, ...) is a number: it may divide or be exponent."""
    if isinstance(value, Poly) and value.degree <= 0:
        return value.terms.get((0, 0, 0), 0)
    return value


def _call(node, arg):
    try:
        value = FUNCTIONS[node.func](float(arg))
    except (ValueError, OverflowError):
        raise EquationError(f"{node.func}({float(arg):g}) is undefined", node.col) from None
    if not math.isfinite(value):
        raise EquationError(f"{node.func}({float(arg):g}) is not finite", node.col)
    return value


def _binary(node, left, right):
    op = node.op
    if op == "^":
        n = _constant_exponent_value(right, node.col)
        if _is_constant(left):
            return _checked(left**n, node.col)
        return left**n
    if op == "/":
        if right == 0:
            raise EquationError("division by zero", node.col)
        if _is_constant(left):
            return _checked(left / right, node.col)
        return left.scale(1 / right if isinstance(right, float) else Fraction(1) / right)
    if _is_constant(left) and _is_constant(right):
        result = left + right if op == "+" else left - right if op == "-" else left * right
        return _checked(result, node.col)
    if op == "*":
        if _is_constant(left):
            return right.scale(left)
        if _is_constant(right):
            return left.scale(right)
        return left * right
    left, right = _as_poly(left), _as_poly(right)
    return left + right if op == "+" else left - right


def _constant_exponent_value(value, col):
    if isinstance(value, float):
        value = int(round(value))
    return int(value)


def _checked(value, col):
    if isinstance(value, float) and not math.isfinite(value):
        raise EquationError("a constant overflows", col)
    return value


def _coerce_param(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, float, Fraction)):
        raise EquationError(f"parameter {name!r} must be a number, not {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise EquationError(f"parameter {name!r} is not finite")
    return value


def expand(text_or_tree, params=None):
    """Expand an equation to a Poly. ``params`` maps parameter names to numbers."""
    tree = parse(text_or_tree) if isinstance(text_or_tree, str) else text_or_tree
    params = {k: _coerce_param(k, v) for k, v in (params or {}).items()}
    fold(tree, _Checker(params))
    poly = _as_poly(fold(tree, _ConstEval(params)))
    for c in poly.terms.values():
        try:
            finite = math.isfinite(float(c))
        except OverflowError:
            finite = False
        if not finite:
            raise EquationError("a coefficient is too large for float64")
    if poly.degree < 0:
        raise EquationError("equation is identically zero")
    if poly.degree == 0:
        raise EquationError("equation is a nonzero constant: it has no zero set")
    return poly


def parameters(text):
    """Parameter names used by an equation, sorted."""
    return sorted(names_in(parse(text)))


def total_degrees(n):
    """(n, n, n) the total degree i + j + k of each slot of a dense monomial array c[i, j, k]."""
    i, j, k = np.indices((n,) * 3)
    return i + j + k


def evaluate(poly_array, points):
    """f at points (..., 3) from a dense monomial array, by Horner in z, y, x (float64)."""
    points = np.asarray(points, dtype=float)
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    n = poly_array.shape[0]
    result = np.zeros(points.shape[:-1])
    for i in range(n - 1, -1, -1):
        inner_y = np.zeros(points.shape[:-1])
        for j in range(n - 1 - i, -1, -1):
            inner_z = np.zeros(points.shape[:-1])
            for k in range(n - 1 - i - j, -1, -1):
                inner_z = inner_z * z + poly_array[i, j, k]
            inner_y = inner_y * y + inner_z
        result = result * x + inner_y
    return result


def translated(poly_array, centre, scale):
    """Dense monomials of g(t) = f(centre + scale t) (f's Taylor form at centre, scaled): per
    axis (a + s t)^i = sum_k C(i, k) a^(i - k) s^k t^k (the binomial theorem), one matrix an axis,
    contracted with f's coefficients c[i, j, k]."""
    n = poly_array.shape[0]
    i, k = np.indices((n, n))
    binomial = np.vectorize(math.comb)(i, k)  # 0 where k > i
    mats = [binomial * float(a) ** np.maximum(i - k, 0) * float(scale) ** k for a in centre]
    return np.einsum("ijk,ia,jb,kc->abc", poly_array, *mats, optimize=True)


VALUE_CHUNK = 32768  # points per pass: the pass's arrays stay in the CPU's cache
# At most this many points, f and grad f come from dense contractions (_few_points): a handful of
# numpy calls, where the sums over the terms make several per term. Measured (a scratch run): at
# 5 points Sarti's dodecic (84 terms) 0.10 ms against 0.66, at 100 0.21 against 0.70, at 256
# 1.08 against 0.76; Kummer's quartic 0.11 against 0.17 at 100.
FEW_POINTS = 128


def value_and_gradient(poly_array, points, gradient=True):
    """f (N,) and grad f (N, 3) (None unless gradient) at points (N, 3), float64, taken
    VALUE_CHUNK points at a time (about twice as fast as one pass over a million: measured)."""
    points = np.asarray(points, dtype=float)
    if len(points) <= FEW_POINTS:
        return _few_points(poly_array, points, gradient)
    if len(points) <= VALUE_CHUNK:
        return _value_and_gradient(poly_array, points, gradient)
    f = np.empty(len(points))
    grad = np.empty((len(points), 3)) if gradient else None
    for s in range(0, len(points), VALUE_CHUNK):
        part = slice(s, s + VALUE_CHUNK)
        value, slope = _value_and_gradient(poly_array, points[part], gradient)
        f[part] = value
        if gradient:
            grad[part] = slope
    return f, grad


def _few_points(poly_array, points, gradient=True):
    """f and grad f as _value_and_gradient gives them, from dense_derivatives."""
    part = dense_derivatives(poly_array, points, 1 if gradient else 0)
    if not gradient:
        return part[0, 0, 0], None
    return part[0, 0, 0], np.stack([part[1, 0, 0], part[0, 1, 0], part[0, 0, 1]], axis=-1)


def dense_derivatives(poly_array, points, order):
    """f's derivatives up to `order` (0, 1 or 2) at points (N, 3), keyed by their orders
    (dx, dy, dz), by contracting the dense coefficients with the points' tables of powers and of
    their derivatives, one variable at a time: F_pij = sum_k c_ijk t_k(z_p) (a matrix product per
    table t), G_pi = sum_j t_j(y_p) F_pij, then over x; each derivative puts the derivative's
    table (e t^(e-1), e (e-1) t^(e-2)) in its variable's place. A score of numpy calls, where the
    sums over the terms make several per term (few points: _few_points here, the singular-point
    search's Hessians in singular._few_points)."""
    c = np.asarray(poly_array, float)
    points = np.asarray(points, float)
    d, n = c.shape[0] - 1, len(points)
    t0 = np.ones((3, n, d + 1))  # t0[a, p, e] = points[p, a]^e, then its derivatives
    for e in range(1, d + 1):
        t0[:, :, e] = t0[:, :, e - 1] * points.T
    e = np.arange(d + 1)
    tables = [t0]
    if order >= 1:
        tables.append(np.zeros_like(t0))
        tables[1][:, :, 1:] = t0[:, :, :-1] * e[1:]
    if order >= 2:
        tables.append(np.zeros_like(t0))
        tables[2][:, :, 2:] = t0[:, :, :-2] * (e[2:] * e[1:-1])
    rows = c.reshape(-1, d + 1).T  # (k, i * (d + 1) + j)
    by_z = [(t[2] @ rows).reshape(n, d + 1, d + 1) for t in tables]  # z's order 0, 1, 2
    # over y: G[(order in y, order in z)] (n, i)
    by_y = {(a, b): np.einsum("pij,pj->pi", by_z[b], t[1]) for a, t in enumerate(tables)
            for b in range(order + 1) if a + b <= order}  # fmt: skip
    return {
        (a, b, k): np.einsum("pi,pi->p", tables[a][0], by_y[b, k])
        for (b, k) in by_y
        for a in range(order + 1 - b - k)
    }


def _value_and_gradient(poly_array, points, gradient=True):
    """f (N,) and grad f (N, 3) (None unless gradient) at points (N, 3), float64, visiting only
    the nonzero coefficients: f = sum_i x^i A_i(y, z), A_i = sum_j y^j B_ij(z),
    B_ij = sum_k c_ijk z^k, from tables of powers; the derivatives follow term by term
    (d/dx x^i = i x^(i-1)). Symmetric record surfaces have few nonzero terms (Sarti's dodecic
    84 of 455), where this is several times faster than Horner."""
    points = np.asarray(points, dtype=float)
    c = np.asarray(poly_array, float)
    d = c.shape[0] - 1
    powers = [[np.ones(len(points))] for _ in range(3)]
    for axis in range(3):
        for _ in range(d):
            powers[axis].append(powers[axis][-1] * points[:, axis])
    px, py, pz = powers
    zero = np.zeros(len(points))
    f = zero.copy()
    fx, fy, fz = (zero.copy() for _ in range(3)) if gradient else (None, None, None)
    for i in np.unique(np.nonzero(c)[0]):
        a, ay, az = zero.copy(), zero.copy(), zero.copy()
        for j in np.unique(np.nonzero(c[i])[0]):
            b, bz = zero.copy(), zero.copy()
            for k in np.nonzero(c[i, j])[0]:
                b += c[i, j, k] * pz[k]
                if gradient and k:
                    bz += (k * c[i, j, k]) * pz[k - 1]
            a += py[j] * b
            if gradient:
                if j:
                    ay += j * py[j - 1] * b
                az += py[j] * bz
        f += px[i] * a
        if gradient:
            if i:
                fx += i * px[i - 1] * a
            fy += px[i] * ay
            fz += px[i] * az
    return f, (np.stack([fx, fy, fz], axis=-1) if gradient else None)
