"""``springlab fit``: fit the model to a recorded motion from the command line, without a window.

    springlab fit data.csv --fix m=0.2 --free k,b,x0,v0,x_eq
    springlab fit data.csv --law "k*x + eps*x**3" --free k,b,eps,x0,v0,x_eq --fix m=0.2 --json
    springlab fit --sample --fix m=0.2

Prints each fitted value with its standard error and the residual, or one
line saying why the file or the fit was refused. Exit status: 0 for a fit,
1 for a fit that did not converge, 2 for bad arguments and refusals.
Parsing and ``--help`` import neither numpy nor the model.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

__all__ = ["main", "build_fit_parser", "parse_assignments", "plus_minus", "SAMPLE_NAME", "SAMPLE_MASS"]

USAGE_ERROR = 2
NOT_CONVERGED = 1
#: The recording shipped with SpringLab (``springlab.resources``), and the mass its spring carried [kg].
SAMPLE_NAME = "sample-spring.csv"
SAMPLE_MASS = 0.2


def parse_assignments(text: str) -> dict[str, float]:
    """``"m=0.2,A=0"`` as {"m": 0.2, "A": 0.0}; ``ArgumentTypeError`` in words otherwise."""
    values: dict[str, float] = {}
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        name, sep, number = part.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier():
            raise argparse.ArgumentTypeError(f"expected NAME=VALUE such as m=0.2; got {part!r}")
        try:
            value = float(number)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be set to a number, e.g. {name}=0.2; got {number.strip()!r}"
                                             ) from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{name} must be a finite number; got {number.strip()!r}")
        values[name] = value
    return values


def _names(text: str) -> tuple[str, ...]:
    names = tuple(p.strip() for p in text.split(",") if p.strip())
    if not names:
        raise argparse.ArgumentTypeError("name at least one quantity to fit, e.g. --free k,b,x0,v0")
    return names


def build_fit_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="springlab fit",
        description="Fit the spring-mass model (its laws and driving) to a recorded motion: a CSV or text export "
                    "of positions (motion sensor, Tracker) or accelerations (phyphox). Prints each free quantity "
                    "with its standard error, and the residual.",
        epilog="Quantities: m, k, b, A, omega, the law's constants, x0, v0 (the state at the first measured time), "
               "x_eq (equilibrium in the sensor's coordinates; a_offset for an accelerometer) and t0 (the "
               "driving's clock at the first measured time). From free motion fix one of m, k, b (usually m).")
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("data", nargs="?", metavar="DATA.csv", help="the recording (CSV or text table)")
    source.add_argument("--sample", action="store_true",
                        help=f"fit the sample recording that comes with SpringLab (a {SAMPLE_MASS} kg mass)")
    parser.add_argument("--law", metavar="FORMULA", help="the spring law k(x), e.g. \"k*x + eps*x**3\" "
                        "(default k*x); constants it names start at 0 unless --fix or --start sets them")
    parser.add_argument("--damping", metavar="FORMULA", help="the damping law b(v), e.g. \"b*v\" (default)")
    parser.add_argument("--forcing", metavar="FORMULA", help="the driving F(t), e.g. \"A*sin(omega*t)\" (default)")
    parser.add_argument("--free", type=_names, default=None, metavar="NAMES",
                        help="comma-separated quantities to fit (default k,b,x0,v0 and x_eq or a_offset, "
                             "less those --fix sets)")
    parser.add_argument("--fix", type=parse_assignments, action="append", default=[], metavar="NAME=VALUE,...",
                        help="values of quantities that are not free, e.g. m=0.2 (default m=1, b=0, A=0)")
    parser.add_argument("--start", type=parse_assignments, action="append", default=[], metavar="NAME=VALUE,...",
                        help="starting values of free quantities (default: read off the data)")
    parser.add_argument("--time", metavar="COLUMN", help="the time column's header label (when the file is unclear)")
    parser.add_argument("--column", metavar="COLUMN", help="the motion's column header label")
    parser.add_argument("--time-unit", metavar="UNIT", help="the time column's unit: s or ms")
    parser.add_argument("--unit", metavar="UNIT", help="the motion's unit: m, cm, mm or m/s^2")
    parser.add_argument("--scheme", default="rk4", help="the integration scheme (default rk4)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    return parser


def plus_minus(value: float, error: float) -> str:
    """``value ± error`` to the error's second significant digit: 8.0012 ± 0.0011."""
    if not (math.isfinite(error) and error > 0.0):
        return f"{value:.6g} ± {error:g}"
    decimals = max(0, 1 - math.floor(math.log10(error)))
    if decimals > 12:
        return f"{value:.6g} ± {error:.2g}"
    return f"{value:.{decimals}f} ± {error:.{decimals}f}"


def _sample_path():
    from importlib.resources import files

    return files("springlab.resources") / SAMPLE_NAME


def _oscillator(args: argparse.Namespace, fixed: dict[str, float], start: dict[str, float]):
    from springlab.model import Oscillator
    from springlab.model.formula import parse_formula

    laws = {name: text for name, text in (("spring", args.law), ("damping", args.damping),
                                          ("forcing", args.forcing)) if text is not None}
    constants: dict[str, float] = {}
    for law, text in laws.items():
        for name in parse_formula(law, text).constant_names():
            constants[name] = start.get(name, fixed.get(name, 0.0))
    numbers = {name: value for name, value in {**fixed, **start}.items() if name in ("m", "k", "b", "A", "omega")}
    if args.sample and "m" not in numbers:
        numbers["m"] = SAMPLE_MASS
    return Oscillator(**numbers, **laws, constants=constants)


def _report(result, measurement, label: str) -> str:
    from springlab.model.fit_model import QUANTITIES

    lines = [f"{label}: {measurement.source.partition(': ')[2] or 'the recording'}, {len(measurement)} samples "
             f"over {measurement.duration:.4g} s" + (f" ({measurement.skipped} rows without numbers skipped)"
                                                     if measurement.skipped else "")]
    lines += [f"  note: {note}" for note in measurement.notes]
    width = max(len(name) for name in result.free)
    for name in result.free:
        unit = QUANTITIES.get(name, "").partition("[")[2].partition("]")[0]
        lines.append(f"  {name:<{width}} = {plus_minus(result.values[name], result.stderr[name])}"
                     + (f" {unit}" if unit else ""))
    unit = "m" if measurement.quantity == "x" else "m/s²"
    lines.append(f"residual rms {result.residual_rms:.3g} {unit} over {len(measurement)} samples "
                 f"({result.evaluations} evaluations)")
    strong = [(a, b, result.correlation[i, j]) for i, a in enumerate(result.free)
              for j, b in enumerate(result.free) if j > i and abs(result.correlation[i, j]) > 0.95]
    lines += [f"  note: {a} and {b} are strongly correlated ({c:+.3f}): fixing one would tighten the other"
              for a, b, c in strong]
    if not result.converged:
        lines.append(f"warning: {result.message}")
    return "\n".join(lines)


def _as_json(result, measurement) -> str:
    return json.dumps({
        "source": measurement.source, "samples": len(measurement), "quantity": measurement.quantity,
        "notes": list(measurement.notes), "free": list(result.free), "values": result.values,
        "stderr": result.stderr, "correlation": [[float(c) for c in row] for row in result.correlation],
        "residual_rms": result.residual_rms, "converged": result.converged, "message": result.message,
        "oscillator": {"m": result.oscillator.m, "k": result.oscillator.k, "b": result.oscillator.b,
                       "A": result.oscillator.A, "omega": result.oscillator.omega,
                       "spring": result.oscillator.spring, "damping": result.oscillator.damping,
                       "forcing": result.oscillator.forcing, "constants": dict(result.oscillator.constants)},
        "x0": result.x0, "v0": result.v0, "x_eq": result.x_eq, "a_offset": result.a_offset, "t0": result.t0,
    }, indent=2)


def main(argv: Sequence[str]) -> int:
    """Run ``springlab fit`` with the arguments after ``fit``; returns the exit status."""
    parser = build_fit_parser()
    args = parser.parse_args(list(argv))
    fixed = {name: value for group in args.fix for name, value in group.items()}
    start = {name: value for group in args.start for name, value in group.items()}
    both = sorted(set(fixed) & set(args.free or ()))
    if both:
        parser.error(f"{', '.join(both)} cannot be both fixed (--fix) and free (--free)")
    from springlab.model import FitError, Measurement, RecordingError, fit

    path = _sample_path() if args.sample else args.data
    label = SAMPLE_NAME if args.sample else str(args.data)
    try:
        measurement = Measurement.from_csv(path, time=args.time, value=args.column, time_unit=args.time_unit,
                                           value_unit=args.unit)
        osc = _oscillator(args, fixed, start)
        offset = "x_eq" if measurement.quantity == "x" else "a_offset"
        free = args.free or tuple(name for name in ("k", "b", "x0", "v0", offset) if name not in fixed)
        state = {name: {**fixed, **start}[name] for name in ("x0", "v0", "x_eq", "a_offset", "t0")
                 if name in {**fixed, **start}}
        known = {"m", "k", "b", "A", "omega", *osc.constants, "x0", "v0", "x_eq", "a_offset", "t0"}
        unknown = sorted((set(fixed) | set(start)) - known)
        if unknown:
            raise FitError(f"{', '.join(unknown)}: not a quantity of this fit; --fix and --start take m, k, b, "
                           "A, omega, the law's constants, x0, v0, x_eq, a_offset and t0")
        result = fit(osc, measurement, free, scheme=args.scheme, **state)
    except (RecordingError, FitError, ValueError) as error:  # every refusal is a sentence for the user
        print(f"springlab fit: {error}", file=sys.stderr)
        return USAGE_ERROR
    print(_as_json(result, measurement) if args.json else _report(result, measurement, label))
    return 0 if result.converged else NOT_CONVERGED
