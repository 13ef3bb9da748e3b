"""Unrolled GLSL for the blossom of degree d (seed eq. 3 and Lemma 1).

The loop-based alternative is shaders/blossom_horner.glsl. Both variants fill ``c[0..DEGREE]``
with the univariate Bernstein coefficients of f along the
segment from barycentric point ``alpha`` (entry) to ``gamma`` (exit): c_k = B(f)(alpha^(d-k),
gamma^k). Coefficients b_(a1,a2,a3) (a4 implied) are read from ``surf.coef`` in the packed order
of :func:`addon.core.bernstein.bernstein_indices`.
"""

from ..core.bernstein import bernstein_indices

COMPONENTS = "xyzw"


def _name(prefix, a):
    return f"{prefix}_{a[0]}_{a[1]}_{a[2]}"


def _indices(m):
    return bernstein_indices(m)


def load_coefficients(d):
    lines = [
        f"  /* Bernstein coefficients b_(a1,a2,a3) of degree {d}, a4 = {d} - a1 - a2 - a3 */",
        "  int base = block * COEF_VEC4S;",
    ]
    for i, a in enumerate(_indices(d)):
        lines.append(f"  float {_name('b', a)} = surf.coef[base + {i // 4}].{COMPONENTS[i % 4]};")
    return lines


def casteljau_level(src, dst, m, beta):
    """One level (degree m -> m-1): dst_a = beta . (src_a+e1, src_a+e2, src_a+e3, src_a)."""
    lines = []
    for a in _indices(m - 1):
        a1, a2, a3 = a
        args = ", ".join(_name(src, x) for x in ((a1 + 1, a2, a3), (a1, a2 + 1, a3), (a1, a2, a3 + 1), a))
        lines.append(f"  float {_name(dst, a)} = dot({beta}, vec4({args}));")
    return lines


def shared_unrolled(d):
    """The gamma steps are shared by all coefficients; each c_k finishes with d-k alpha steps."""
    lines = load_coefficients(d)
    gamma_prefix = "b"
    for k in range(d + 1):
        lines.append(f"  /* c[{k}] = B(f)(alpha^{d - k}, gamma^{k}) */")
        prev = gamma_prefix
        for step in range(d - k):
            cur = f"g{k}a{step + 1}"
            lines += casteljau_level(prev, cur, d - k - step, "alpha")
            prev = cur
        lines.append(f"  c[{k}] = {_name(prev, (0, 0, 0))};")
        if k < d:
            nxt = f"g{k + 1}"
            lines.append(f"  /* gamma step {k + 1} */")
            lines += casteljau_level(gamma_prefix, nxt, d - k, "gamma")
            gamma_prefix = nxt
    return lines


def seed_unrolled(d):
    """The seed's literal unrolling: every coefficient's blossom from scratch (eq. 3)."""
    lines = load_coefficients(d)
    for k in range(d + 1):
        lines.append(f"  /* c[{k}] = B(f)(gamma^{k}, alpha^{d - k}), unrolled on its own */")
        prev = "b"
        for step in range(d):
            beta = "gamma" if step < k else "alpha"
            cur = f"k{k}s{step + 1}"
            lines += casteljau_level(prev, cur, d - step, beta)
            prev = cur
        lines.append(f"  c[{k}] = {_name(prev, (0, 0, 0))};")
    return lines


def ray_coefficients(d, style):
    body = {"shared": shared_unrolled, "seed": seed_unrolled}[style](d)
    head = [
        f"/* Blossom of degree {d} along the ray ({style}): c_k = B(f)(alpha^(d-k), gamma^k). */",
        "void ray_coefficients(int block, vec4 alpha, vec4 gamma, out float c[DEGREE + 1])",
        "{",
    ]
    return "\n".join(head + body + ["}"])
