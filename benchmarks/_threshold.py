"""What the bench_threshold_*.py scripts share: the problem, the settings, the targets,
the high-resolution reference threshold and the script skeleton.

No solver here: every threshold, root and eigenvalue comes from the toolkit
(``stability.find_threshold``, ``stability.smallest`` ...).  Import this module
after ``_common`` (which pins the BLAS threads before numpy is imported).
"""
from __future__ import annotations

import _common as C  # first: pins BLAS threads before numpy is imported

import time

import basestates as bs
from stability import DEFAULTS, find_threshold

PROBLEM = bs.Problem(nu=0.47, x0=0.3)
PROBLEM_INFO = dict(nu=PROBLEM.nu, x0=PROBLEM.x0, A="inf", tau=0.0)
MODES = tuple(range(3, 15))
MODEL = "coupled"
#: find_threshold()'s default resolution (48 and 96 when these scripts were written)
N_OP, N_BASE = DEFAULTS.N, DEFAULTS.N_base
#: the targets of the threshold issues; printed as met / MISSED, never asserted
TARGETS = dict(eig_ms=10.0, root_ms=100.0, threshold_s=0.5, newton_s=0.12, newton_ratio=5.0)
#: the threshold algorithms of find_threshold() (Settings.method)
METHODS = ("newton", "sweep")


def state16():
    """The base state at d/h = 16 (near the threshold 16.84) at N_base."""
    return bs.branch(PROBLEM, [16.0], N=N_BASE)[0]


def reference(quick: bool = False) -> dict:
    """The threshold at high resolution (N = 96, N_base = 160; quick: 64, 128), by
    find_threshold(method='sweep'), which roots every searched mode."""
    N, N_base = (64, 128) if quick else (96, 160)
    t0 = time.perf_counter()
    r = find_threshold(PROBLEM, modes=MODES, N=N, N_base=N_base, check=False, method="sweep")
    return dict(N=N, N_base=N_base, m=r.m, d_w=r.d_w_over_h, seconds=time.perf_counter() - t0,
                modes_d_w={t.m: t.d_w_over_h for t in r.modes})


def profile_parts(rows) -> dict:
    """Cumulative time of the toolkit's main stages from a C.profile_rows() row list."""
    stages = {"base-state Newton": ("basestates/lifted.py", "(newton)"),
              "assemble": ("stability/operator.py", "(assemble)"),
              "eigen.solve": ("stability/eigen.py", "(solve)")}
    return {label: sum(r["cumtime"] for r in rows
                       if f in r["function"] and r["function"].endswith(name))
            for label, (f, name) in stages.items()}


def add_method(p, default="newton"):
    p.add_argument("--method", choices=METHODS, default=default,
                   help=f"find_threshold(method=...) (default {default})")


def run(name: str, doc: str, measure, report, add_args=None) -> int:
    """Parse the common options (and ``add_args``), measure, write the JSON, report.

    ``measure(args)`` returns the dict of results (merged into the JSON next to the
    environment, the problem and the targets); ``report(out)`` prints the tables.
    """
    p = C.parser(doc.strip().splitlines()[0])
    if add_args:
        add_args(p)
    args = p.parse_args()
    env = C.start(name)
    out = dict(environment=env, problem=PROBLEM_INFO, targets=TARGETS)
    out.update(measure(args))
    path = C.write_json(name, out, args.out)
    report(out)
    print(f"\nwrote {path}")
    return 0
