"""The kernel's refusals and its memory on hostile shapes (issue 11, kernel findings).

Each case runs in a fresh interpreter: import subdiv, warm up, note the peak RSS, run the
call, and report the outcome, the wall seconds and the growth of the peak RSS over that
baseline. For the calls that run (long masks on wide data, projections onto the limit
curve), the ratio of that growth to the output's size says how close the call stays to
"memory in proportion to the output" (before the column chunks, 4000 taps on 10^5 columns
took more than 4 GiB for 3 MiB). The projection is compared with the naive whole-array sum
of rolled copies, what ``project_to_limit`` did before (an in-place projection has a
ratio near 0: it allocates only its workspace).

Run: ``PYTHONPATH=python python benchmarks/kernel_limits.py`` (about 15 s);
``--smoke`` runs the quick refusals only, in seconds.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "reliability"))
from isolated import run_isolated  # the one peak-memory helper

QUICK = [
    ("arity 2^31, levels 0",
     "subdiv.refine(subdiv.Mask([1, 1], arity=2**31), np.zeros((2, 1)), 0)"),
    ("_kernel arity 2^62", "_kernel.refine_closed(np.zeros((2, 1)), np.ones(2), 0, 2**62, 1)"),
    ("_kernel in_first != 0 plan",
     "_kernel.refine_into(np.ones((1, 3, 2)), np.zeros((1, 8, 2)), np.array([0.25]), -7, 4,"
     " 1, np.array([[0, 1, 1, 0, 8]]), 2, False, 0)"),
    ("float32 coefficient 1e39",
     "subdiv.refine(subdiv.Mask([1e39, 1.0, -1e39], start=-1), np.eye(4, 2), dtype=np.float32)"),
    ("overflow [1e256, 1e256] k=3",
     "subdiv.refine(subdiv.Mask([1e256, 1e256]), np.full((4, 2), 1e100), 3)"),
    ("threads=4096", "out = subdiv.refine('chaikin', np.eye(4, 2), 3, threads=4096)"),
    ("levels=30 over the budget", "subdiv.refine('chaikin', np.zeros((1000, 2)), 30)"),
    ("return_parameters over 40 MiB",
     "subdiv.refine('chaikin', np.zeros((1000, 1)), 12, return_parameters=True,"
     " memory_limit=40 * 2**20)"),
    ("numpy backend, 2^80 budget, k=40",
     "subdiv.refine('chaikin', np.zeros((4, 2)), 40, closed=False, memory_limit=2**80,"
     " backend='numpy')"),
    ("to_limit over its budget",
     "subdiv.project_to_limit('chaikin', P, memory_limit=P.nbytes)"),
]
HEAVY = [
    ("4000 taps on (2, 10^5)",
     "out = subdiv.refine(subdiv.Mask([1 / 2000] * 4000, start=-2000), np.zeros((2, 100000)))"),
    ("1000 taps on (4, 10^5)",
     "out = subdiv.refine(subdiv.Mask([1 / 500] * 1000, start=-500), np.zeros((4, 100000)))"),
    ("to_limit of 4.1M points (2-D)", "out = subdiv.project_to_limit('chaikin', P)"),
    ("to_limit in place", "out = subdiv.project_to_limit('chaikin', P, out=P)"),
    ("CLI --to-limit -k 16, 200 MiB",
     "import tempfile, pathlib\nfrom subdiv.cli.main import main\n"
     "tmp = pathlib.Path(tempfile.mkdtemp())\n"
     "np.save(tmp / 'in.npy', np.random.default_rng(1).random((100, 2)))\n"
     "main(['refine', 'chaikin', '-k', '16', '-i', str(tmp / 'in.npy'), '-o',"
     " str(tmp / 'out.npy'), '--to-limit', '--memory-limit', '200'], standalone_mode=False)\n"
     "out = np.load(tmp / 'out.npy', mmap_mode='r')"),
    ("naive sum of rolls (old to_limit)",
     "st = subdiv.limit_stencil('chaikin')\n"
     "out = sum(w * np.roll(P, -o, axis=0) for o, w in zip(st.offsets, st.as_float()))"),
]
# Built before the baseline, so that the peak counts only what the call allocates.
SETUP = ("import subdiv.analysis.limit\n"
         "P = subdiv.refine('chaikin', np.random.default_rng(0).random((1000, 2)), 12)")



def run(body: str) -> dict:
    result = run_isolated("warnings.simplefilter('ignore')\nout = None\n" + body
                          + "\nreport(out_bytes=getattr(out, 'nbytes', 0))",
                          setup=SETUP if " P" in body or "(P" in body else "",
                          timeout=600, check=False)
    if result["outcome"] != "ok":  # the snippet raised (report not reached) or the child died
        result.update(outcome=result["outcome"].split()[0], out_bytes=0)
    return result


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--smoke", action="store_true", help="the quick refusals only")
    args = ap.parse_args(argv)
    cases = QUICK if args.smoke else QUICK + HEAVY
    print(f"{'case':32} {'outcome':20} {'seconds':>8} {'peak MiB':>9} {'peak/output':>12}")
    for name, body in cases:
        r = run(body)
        ratio = f"{r['mib'] * 2**20 / r['out_bytes']:.1f}" if r["out_bytes"] else "-"
        print(f"{name:32} {r['outcome']:20} {r['seconds']:8.3f} {r['mib']:9.1f} "
              f"{ratio:>12}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
