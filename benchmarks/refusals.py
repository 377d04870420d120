"""How fast and how small the refusals of unbounded exact work are (issue 11, H1/H2/H3).

Each case runs in a fresh interpreter: import subdiv, note the peak RSS, run the hostile
call, and report the outcome, the CPU seconds of the call and the growth of the peak RSS.
Where the work is a symbolic expansion, the same run also times sympy expanding a *smaller*
instance of it (half the power) without subdiv's guard, the alternative to refusing: the
ratio says how much cheaper the refusal is than even the smaller expansion.

Run: ``PYTHONPATH=python python benchmarks/refusals.py`` (about a minute);
``--smoke`` runs three cases in seconds.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "reliability"))
from isolated import run_isolated  # the one peak-memory helper

CASES = [
    ("bind t=(sqrt2+sqrt3+sqrt5+sqrt7)^32",
     "subdiv.scheme('wang-li-2018').bind(t='(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))^32')",
     "(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))^16"),
    ("bind t=(six radicals)^64",
     "subdiv.scheme('wang-li-2018').bind("
     "t='(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13))^64')",
     "(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13))^8"),
    ("mask [(a+b+c+d)^32, 1, 1]",
     "subdiv.Scheme.from_mask('[(a+b+c+d)^32, 1, 1]', params=list('abcd'))",
     "(a+b+c+d)^16"),
    ("mask [(a+...+h)^64, 1, 1]",
     "subdiv.Scheme.from_mask('[(a+b+c+d+e+f+g+h)^64, 1, 1]', params=list('abcdefgh'))",
     "(a+b+c+d+e+f+g+h)^4"),
    ("parse_rules P_{10^9 i} = P_i", "subdiv.parse_rules('P_{10^9 i} = P_i')", ""),
    ("from_rules P_{i+10^64}",
     "subdiv.Scheme.from_rules('P_{2i} = P_{i+10^64}, P_{2i+1} = P_i')", ""),
    ("fractal_report levels=60",
     "subdiv.analysis.fractal.fractal_report('chaikin', np.eye(5, 2), levels=60)", ""),
    ("grid_shift of a 10^5-tap float mask (not a refusal)", "mask.grid_shift()", ""),
    ("grid_shift of a 10^5-tap rational mask (not a refusal)", "exact.grid_shift()", ""),
]
SETUP = {
    CASES[-2][0]: "mask = subdiv.Mask(np.random.default_rng(0).random(100_000))",
    CASES[-1][0]: "from fractions import Fraction\n"
                  "exact = subdiv.Mask([Fraction(k % 7, k % 5 + 1) for k in range(100_000)])",
}


def measure(body: str, smaller: str, setup: str = "") -> dict:
    """The refusal in one fresh interpreter, and sympy expanding ``smaller`` (unguarded)
    in another, so that neither's memory or time counts in the other's."""
    result = run_isolated(body, setup=setup, timeout=600)
    result["alternative"] = None
    if smaller:
        timed = run_isolated(f"""
            expr = subdiv.parse_expression({smaller!r}, list('abcdefgh'))
            start = time.process_time()
            sympy.expand(expr)
            report(alternative=time.process_time() - start)
        """, timeout=600)
        result["alternative"] = timed["alternative"]
    result["outcome"] = result["outcome"].split()[0]
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="three cases, seconds")
    args = parser.parse_args()
    cases = [CASES[0], CASES[4], CASES[6]] if args.smoke else CASES
    print(f"{'case':50} {'outcome':>16} {'cpu s':>8} {'RSS +MiB':>9} "
          f"{'smaller expand s':>17} {'ratio':>8}")
    for name, body, smaller in cases:
        r = measure(body, smaller, SETUP.get(name, ""))
        alt = "" if r["alternative"] is None else f"{r['alternative']:.3f}"
        ratio = "" if r["alternative"] is None else f"{r['alternative'] / max(r['cpu'], 1e-6):.0f}x"
        print(f"{name:50} {r['outcome']:>16} {r['cpu']:8.3f} {r['growth'] / 2**20:9.1f} "
              f"{alt:>17} {ratio:>8}")


if __name__ == "__main__":
    main()
