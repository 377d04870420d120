"""Check of the ``reproduction`` claim: generation and reproduction degrees of a mask.

With ``a(z) = sum_i a_i z^(s+i)`` (s the mask's start) and ``sigma = 1 + ... + z^(m-1)``:

* generation degree g: ``sigma^(g+1)`` divides ``a`` exactly and ``sigma^(g+2)`` does not;
* shift ``tau = a'(1) / m``;
* reproduction degree d: the largest ``d <= g`` with
  ``a^(j)(1) = m tau (tau - 1) ... (tau - j + 1)`` for ``j = 0 .. d`` (Conti and Hormann,
  2011); the derivatives are exact sums ``sum_i a_i (s+i)(s+i-1)...(s+i-j+1)``.

The certificate states g, tau, d and the derivatives ``a^(j)(1)`` for ``j = 0 .. d + 1``
(``0 .. d`` when d = g); each is recomputed and compared, and the first failing identity
(j = d + 1) is shown to fail.

Examples
--------
>>> from subdiv.checker import verify
>>> cert = {"format": "subdiv-certificate", "version": 1, "claim": "reproduction",
...   "mask": {"arity": 2, "start": -1, "coefficients": ["1/2", "1", "1/2"]},
...   "generation_degree": 1, "shift": "0", "reproduction_degree": 1,
...   "derivatives": ["2", "0"]}
>>> verify(cert).ok
True
"""

from __future__ import annotations

from typing import Any

from subdiv.checker.check import (
    LIMITS,
    RefutedError,
    _divide,
    _factor,
    _field,
    _int,
    _mask,
    _rational,
)

# a step of subdiv.checker.verify, which validates the certificate first: no public names
__all__: list[str] = []


def _falling(x: Any, j: int) -> Any:
    out = x * 0 + 1
    for i in range(j):
        out *= x - i
    return out


def reproduction(cert: dict[str, Any]) -> str:
    """The ``reproduction`` claim (see the module docstring).

    Returns the sentence :func:`subdiv.checker.verify` prints; raises ``RefutedError``
    at the first stated fact that is false (``CertificateError`` for a malformed one).

    Examples
    --------
    The linear B-spline ``(1/2, 1, 1/2)`` generates and reproduces degree 1:

    >>> cert = {"format": "subdiv-certificate", "version": 1, "claim": "reproduction",
    ...   "mask": {"arity": 2, "start": -1, "coefficients": ["1/2", "1", "1/2"]},
    ...   "generation_degree": 1, "shift": "0", "reproduction_degree": 1,
    ...   "derivatives": ["2", "0"]}
    >>> reproduction(cert)
    'generation degree 1, shift tau = 0, reproduction degree 1'
    >>> cert["reproduction_degree"] = 0
    >>> reproduction(cert)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    subdiv.checker.check.RefutedError: reproduction degree: ... the reproduction degree is not 0
    """
    from flint import fmpq

    m, a = _mask(cert)
    start = _int(cert["mask"], "start", -10**9, 10**9)
    raw = cert["mask"]["coefficients"]
    first = next(i for i, c in enumerate(raw) if _rational(c, "a coefficient") != 0)
    g = _int(cert, "generation_degree", 0, LIMITS["coefficients"])
    b = _factor(a, m, g + 1)
    if _divide(b, m) is not None:
        raise RefutedError("generation degree", f"sigma^{g + 2} divides a(z): the generation "
                                                f"degree is more than {g}")
    d = _int(cert, "reproduction_degree", 0, g)
    stated = _field(cert, "derivatives", list)
    top = d if d == g else d + 1
    if len(stated) != top + 1:
        raise RefutedError("derivatives", f"{top + 1} derivatives a^(j)(1), j = 0..{top}, "
                                          f"are needed, {len(stated)} are stated")
    exps = [fmpq(start + first + i) for i in range(len(a))]
    found = [sum((c * _falling(e, j) for c, e in zip(a, exps, strict=True)), fmpq(0))
             for j in range(max(top, 1) + 1)]
    for j, (x, y) in enumerate(zip(found, stated, strict=False)):  # found may be longer
        if _rational(y, "a derivative") != x:
            raise RefutedError("derivatives", f"a^({j})(1) = {x}, not {y}")
    tau = found[1] / m
    if _rational(_field(cert, "shift", str), "the shift") != tau:
        raise RefutedError("shift", f"tau = a'(1)/m = {tau}")
    for j in range(top + 1):
        holds = found[j] == m * _falling(tau, j)
        if holds != (j <= d):
            raise RefutedError("reproduction degree", f"the identity a^({j})(1) = m tau..(tau-"
                                                      f"{j - 1}) {'fails' if j <= d else 'holds'}"
                                                      f": the reproduction degree is not {d}")
    return (f"generation degree {g}, shift tau = {tau}, reproduction degree {d}")
