"""The problem options of every command line: the dimensionless groups, or a
sheet in SI units (:func:`add_problem_arguments`, :func:`problem_from_args`).

Shared by ``python -m basestates``, ``python -m stability`` and
``python -m postbuckling``; defaults are :class:`basestates.Problem`'s.
"""
from __future__ import annotations

import argparse
import dataclasses

from harness.options import parse_float

from .sheet import MATERIALS, OUTER_CONDITIONS, SLIP_MODES, Problem, Sheet

__all__ = ["add_problem_arguments", "sheet_from_args", "problem_from_args", "GROUPS"]

_DEFAULT = Problem()
#: the defaults of the optional Sheet fields (r_ind, g, mu)
_SHEET = {f.name: f.default for f in dataclasses.fields(Sheet)
          if f.default is not dataclasses.MISSING}
#: the dimensionless options and the Problem field each sets
GROUPS = {"nu": "nu", "x0": "x0", "a_over_lg": "A", "tau": "tau"}


def add_problem_arguments(p: argparse.ArgumentParser, outer: bool = True,
                          slip: bool = True) -> None:
    """The problem options: the dimensionless groups, or a sheet in SI units.

    Defaults are those of :class:`basestates.Problem`; with a sheet the groups
    follow from it, and giving one of them as well is refused by name.
    ``outer``, ``slip``: offer --outer and --slip (a command whose model has
    no such choice does not offer them).
    """
    d = _DEFAULT
    g = p.add_argument_group("dimensionless problem (used unless a sheet is given)")
    g.add_argument("--nu", type=parse_float, default=None,
                   help=f"Poisson's ratio in (-1, 0.5] (default {d.nu}, or the material's)")
    g.add_argument("--x0", type=parse_float, default=None,
                   help=f"r_ind / l_g (default {d.x0})")
    g.add_argument("--a-over-lg", type=parse_float, default=None,
                   help=f"sheet radius a / l_g, 'inf' allowed (default {d.A})")
    g.add_argument("--tau", type=parse_float, default=None,
                   help=f"relative frictional stress mu a h / l_g^2, Eq. 32 (default {d.tau:g})")
    if outer:
        g.add_argument("--outer", choices=OUTER_CONDITIONS, default=d.outer,
                       help="in-plane condition at R: 'sliding' couples to the frictional "
                            "contact region, 'clamped' is the paper's u_r(R) = 0")
    if slip:
        g.add_argument("--slip", choices=SLIP_MODES, default=None,
                       help="contact region on loading: 'partial' slides in R < r < r* and is "
                            "stuck beyond until r* reaches a (d = d*), 'complete' slides "
                            f"everywhere, as the paper's Sec. V (default {d.slip}; with mu = 0 "
                            "or a/l_g = inf both are complete slip)")
    s = p.add_argument_group("sheet in SI units (replaces the groups above)")
    s.add_argument("--material", choices=sorted(MATERIALS),
                   help="a material of the paper's Table I (sets E, nu, rho, mu; an "
                        "explicit --E, --nu, --rho or --mu overrides it)")
    s.add_argument("--E", type=parse_float, help="Young's modulus [Pa]")
    s.add_argument("--rho", type=parse_float, help="density [kg/m^3]")
    s.add_argument("--h", type=parse_float, help="thickness [m]")
    s.add_argument("--a", type=parse_float, help="sheet radius [m]")
    s.add_argument("--mu", type=parse_float, default=None,
                   help="friction coefficient (default: the material's, else 0)")
    s.add_argument("--r-ind", type=parse_float, default=None,
                   help=f"indenter radius [m] (default {_SHEET['r_ind']:g})")
    s.add_argument("--g", type=parse_float, default=None,
                   help=f"gravity [m/s^2] (default {_SHEET['g']:g})")


def sheet_from_args(args, mu=None) -> Sheet | None:
    """The SI sheet of the arguments, or None when only groups were given."""
    if args.material is None and args.E is None:
        return None
    missing = [n for n in ("h", "a") if getattr(args, n) is None]
    if missing:
        raise ValueError("a sheet in SI needs " + ", ".join(f"--{n}" for n in missing)
                         + " (metres)")
    mu = args.mu if mu is None else mu
    if args.material is not None:
        sheet = Sheet.from_material(args.material, h=args.h, a=args.a, r_ind=_sheet_value(
            args, "r_ind"), mu=mu, rho=args.rho, g=_sheet_value(args, "g"))
        overrides = {k: getattr(args, k) for k in ("E", "nu") if getattr(args, k) is not None}
        return dataclasses.replace(sheet, **overrides) if overrides else sheet
    missing = [n for n in ("rho",) if getattr(args, n) is None]
    if args.nu is None:
        missing.append("nu")
    if missing:
        raise ValueError("--E needs " + ", ".join(f"--{n}" for n in missing))
    return Sheet(E=args.E, nu=args.nu, rho=args.rho, h=args.h, a=args.a,
                 mu=0.0 if mu is None else mu, r_ind=_sheet_value(args, "r_ind"),
                 g=_sheet_value(args, "g"))


def _sheet_value(args, name):
    value = getattr(args, name, None)
    return _SHEET[name] if value is None else value


#: options that describe a sheet in SI and mean nothing without one
SI_ONLY = ("h", "a", "rho", "mu", "r_ind", "g")


def _refuse_loose_si(args, mu=None) -> None:
    given = [f"--{k.replace('_', '-')} {getattr(args, k):g}" for k in SI_ONLY
             if getattr(args, k, None) is not None and not (k == "mu" and mu is not None)]
    if given:
        what = ("is an SI sheet parameter: it needs" if len(given) == 1
                else "are SI sheet parameters: they need")
        raise ValueError(f"{', '.join(given)} {what} a sheet (--material, or --E with --rho, "
                         "--nu, --h, --a); the dimensionless problem takes --nu, --x0, "
                         "--a-over-lg, --tau")


def _refuse_clamped_with_contact(args) -> None:
    """A clamped edge at R is the paper's u_r(R) = 0: no contact region, so no
    sheet radius, friction or slip to apply."""
    if getattr(args, "outer", None) != "clamped":
        return
    given = [flag for flag, dest in (("--a-over-lg", "a_over_lg"), ("--tau", "tau"),
                                     ("--slip", "slip"), ("--a", "a"), ("--mu", "mu"))
             if getattr(args, dest, None) is not None]
    if given:
        them = "it" if len(given) == 1 else "them"
        raise ValueError(f"--outer clamped fixes u_r(R) = 0 and has no contact region: "
                         f"{', '.join(given)} would not apply (drop {them}, or use --outer "
                         "sliding)")


def problem_from_args(args, mu=None) -> tuple[Problem, Sheet | None]:
    """The Problem (and the Sheet, if one was given) of parsed problem options.

    Every option applies or is refused by name (ValueError): SI sheet
    parameters without a sheet, dimensionless groups with one, and a/l_g,
    tau, slip (or a, mu) with a clamped edge.
    """
    outer = getattr(args, "outer", _DEFAULT.outer)
    slip = getattr(args, "slip", None)
    _refuse_clamped_with_contact(args)
    sheet = sheet_from_args(args, mu)
    if sheet is None:
        _refuse_loose_si(args, mu)
    slip = _DEFAULT.slip if slip is None else slip
    if sheet is not None:
        given = [f"--{k.replace('_', '-')}" for k in ("x0", "a_over_lg", "tau")
                 if getattr(args, k, None) is not None]
        if given:
            raise ValueError(f"{', '.join(given)} cannot be combined with a sheet in SI "
                             "(--material or --E): the sheet sets tau, a/l_g and x0 "
                             "(change --mu, --a, --h or --r-ind instead)")
        return sheet.problem(outer=outer, slip=slip), sheet
    groups = {field: getattr(args, dest) for dest, field in GROUPS.items()
              if getattr(args, dest, None) is not None}
    return Problem(**groups, outer=outer, slip=slip), None
