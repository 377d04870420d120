"""Shared helpers for the test-suite: exact polynomial reproduction and symmetry checks."""

from __future__ import annotations

import sympy

from subdiv.core.catalog import names as catalogue_names
from subdiv.core.mask import Mask

X = sympy.Symbol("x")


def reproduces_degree(mask: Mask, degree: int) -> bool:
    """True when one step maps samples of every x^k (k <= degree) at the control
    parameters j to samples at the refined parameters (i + mu)/m - mu, exactly."""
    m, mu = mask.arity, mask.grid_shift()
    for k in range(degree + 1):
        for i in range(-2 * m, 2 * m):
            total = sympy.Integer(0)
            for e, c in mask.items():
                if (i - e) % m == 0:
                    j = (i - e) // m
                    total += c * sympy.Integer(j) ** k
            target = ((sympy.Integer(i) + mu) / m - mu) ** k
            if sympy.simplify(total - target) != 0:
                return False
    return True


def reproduction_degree(mask: Mask, limit: int = 12) -> int:
    """Largest degree reproduced (-1 if not even constants)."""
    d = -1
    while d < limit and reproduces_degree(mask, d + 1):
        d += 1
    return d


def is_symmetric(mask: Mask) -> bool:
    """a(z) = z^s a(1/z) for s = start + stop (symmetric coefficient sequence)."""
    c = mask.coefficients
    return all(sympy.simplify(a - b) == 0 for a, b in zip(c, reversed(c), strict=True))


# Bound test instances of every catalogue family, shared by the refinement tests ----------

TEST_VALUES = {
    "wang-li-2018": {"t": "3/10"},
    "tan-wang-shi-2017": {"u": "1/2", "v": "1/2"},
    "four-point": {"w": "1/16"},
    "six-point": {"w": "1/100"},
    "ternary-four-point": {"mu": "1/12"},
    "cao-tan-2013": {"v": "1/3"},
}
"""Parameter values at which each parametric catalogue family is tested."""

TEST_SCHEMES = [*catalogue_names(), "b-spline:4", "b-spline:3:3", "dubuc-deslauriers:3:3"]
"""Catalogue names, with ``:``-separated integer options (b-spline:degree[:arity],
dubuc-deslauriers:n:arity)."""


def make_scheme(name: str):
    """The bound catalogue scheme for a TEST_SCHEMES entry."""
    import subdiv

    base, *opts = name.split(":")
    options: dict[str, int] = {}
    if base == "b-spline" and opts:
        options["degree"] = int(opts[0])
        if len(opts) > 1:
            options["arity"] = int(opts[1])
    if base == "dubuc-deslauriers" and opts:
        options.update(n=int(opts[0]), arity=int(opts[1]))
    return subdiv.scheme(base, **options, **TEST_VALUES.get(base, {}))


def exact_binary_norm(mask: Mask, n: int, levels: int = 1):
    """||((1/2) S_{n+1})^L||_inf from a bound rational binary mask alone, in fractions.

    Written independently of :mod:`subdiv.analysis`: divide a(z) by (1+z) n+1 times by
    synthetic division (the remainder must vanish), a^(n+1) = 2^(n+1) a / (1+z)^(n+1), then
    the L-step mask prod_k b(z^(2^k)) of b = a^(n+1)/2 and its largest residue-class sum of
    absolute values.
    """
    from fractions import Fraction

    c = [Fraction(int(x.p), int(x.q)) for x in mask.coefficients]
    for _ in range(n + 1):
        q = [c[0]]
        for x in c[1:-1]:
            q.append(x - q[-1])
        assert c[-1] - q[-1] == 0, "sum rule fails"
        c = [2 * x for x in q]
    b = [x / 2 for x in c]
    acc = list(b)
    for level in range(1, levels):
        step = 2**level
        new = [Fraction(0)] * (len(acc) + (len(b) - 1) * step)
        for j, y in enumerate(b):
            for i, x in enumerate(acc):
                new[i + j * step] += x * y
        acc = new
    sums = [Fraction(0)] * 2**levels
    for i, x in enumerate(acc):
        sums[i % 2**levels] += abs(x)
    return max(sums)
