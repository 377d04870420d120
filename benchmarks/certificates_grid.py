"""The whole catalogue grid: every scheme with parameters on its sweep window (the window
`subdiv regularity NAME --over P` uses, here with N points per parameter; the sweep's
budget), a Hoelder certificate made and checked at every point, and a count of what is
certified, what has an exact closed form, and why the rest is not. A scheme without
parameters is its one default point.

Run with ``.venv/bin/python benchmarks/certificates_grid.py [N]`` (default 21 points for one
parameter, 6 x 6 for two). Prints a Markdown table (docs/certificates.md) with the time per
scheme next to the anchor: the float analysis without certification at the same points.
"""

from __future__ import annotations

import collections
import sys
import time

from subdiv.analysis.regularity import JSRBudget, exact_grid, hoelder_regularity
from subdiv.analysis.windows import sweep_window
from subdiv.core.catalog import entry, names, scheme

SWEEP = JSRBudget(max_length=12, max_time=3.0, max_vertices=120, candidates=2)
"""The budget of ``subdiv regularity --over`` (python/subdiv/cli/regularity.py)."""


def points(name: str, n: int) -> list[dict[str, object]]:
    s = scheme(name)
    params = list(s.mask.parameters)
    if not params:
        return [{}]
    grids = [exact_grid(*sweep_window(s, p), n if len(params) == 1 else max(2, n // 4 + 1))
             for p in params]
    if len(grids) == 1:
        return [{params[0]: v} for v in grids[0]]
    return [{params[0]: u, params[1]: v} for u in grids[0] for v in grids[1]]


def short(reason: str) -> str:
    return reason.split(";")[0].replace("no polytope certificate: ", "")[:80]


def main(n: int) -> None:
    print("| scheme | points | certified | exact | not certified (why) | s | anchor s |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    total = collections.Counter()
    for name in names():
        s = scheme(name)
        pts = points(name, n)
        certified = exact = 0
        why: collections.Counter[str] = collections.Counter()
        t0 = time.perf_counter()
        for values in pts:
            mask = s.mask.subs(values) if values else scheme(name, **dict(
                entry(name).defaults)).mask
            r = hoelder_regularity(mask, SWEEP)
            if r.certified:
                certified += 1
                exact += r.alpha_exact is not None
            else:
                why[short(r.certificate_note or r.message)] += 1
        spent = time.perf_counter() - t0
        t0 = time.perf_counter()
        for values in pts:
            mask = s.mask.subs(values) if values else scheme(name, **dict(
                entry(name).defaults)).mask
            hoelder_regularity(mask, SWEEP, certify=False)
        anchor = time.perf_counter() - t0
        text = "; ".join(f"{c}: {w}" for w, c in why.most_common()) or "-"
        print(f"| {name} | {len(pts)} | {certified} | {exact} | {text} | {spent:.1f} | "
              f"{anchor:.1f} |", flush=True)
        total.update(points=len(pts), certified=certified, exact=exact)
    print(f"| all | {total['points']} | {total['certified']} | {total['exact']} | | | |")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 21)
