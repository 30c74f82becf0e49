"""The parameters of a fit as the caller wrote them, checked against what the FMUs declare and
made into a start and bounds each; any form that is not understood is a ValueError saying which
parameter and what is accepted."""

from __future__ import annotations

import difflib
import math
import numbers

import pandas as pd

from ._declared import Declared, declared
from ._sweep import PREFIXES

FORMS = ("accepted forms: (lower, upper), starting at the declared default (at the middle where "
         "that lies outside them), or (start, lower, upper); numbers with lower < upper inside "
         "the declared [min, max]")


def resolve(parameters: dict, paths) -> pd.DataFrame:
    """start, lower and upper of each parameter (rows in the given order); `paths` are the
    (actuator, arm) files whose declarations hold the defaults and ranges."""
    variables = {prefix + name: v for prefix, path in zip(PREFIXES, paths)
                 for name, v in declared(path).items()}
    rows = [_one(name, spec, variables) for name, spec in parameters.items()]
    return pd.DataFrame(rows, index=list(parameters), columns=["start", "lower", "upper"])


def _one(name: str, spec, variables: dict[str, Declared]) -> tuple[float, float, float]:
    def bad(why: str) -> ValueError:
        return ValueError(f"fit parameter {name!r}: {why}; {FORMS}")

    var = variables.get(name)
    if var is None:
        raise bad(_unknown(name, variables))
    if var.causality != "parameter" or not var.real:
        raise bad(f"declared with causality {var.causality} and type {var.kind}; fit takes "
                  "real parameters")
    values = _numbers(spec)
    if values is None or len(values) not in (2, 3):
        raise bad(f"{spec!r} is neither (lower, upper) nor (start, lower, upper)")
    *start, lower, upper = values
    if not lower < upper:
        raise bad(f"lower {lower:g} is not below upper {upper:g}")
    if lower < var.min or upper > var.max:
        raise bad(f"bounds [{lower:g}, {upper:g}] reach outside the declared "
                  f"[min, max] = [{var.min:g}, {var.max:g}]")
    if not start:
        inside = var.start is not None and lower <= var.start <= upper
        start = [var.start if inside else (lower + upper) / 2]
    if not (lower <= start[0] <= upper and math.isfinite(start[0])):
        raise bad(f"start {start[0]:g} is not a finite number inside [{lower:g}, {upper:g}]")
    return start[0], lower, upper


def _numbers(spec) -> list[float] | None:
    """The spec as a list of floats, or None unless it is a tuple or list of real numbers."""
    if not isinstance(spec, (tuple, list)):
        return None
    real = [isinstance(x, numbers.Real) and not isinstance(x, bool) and not math.isnan(x)
            for x in spec]
    return [float(x) for x in spec] if all(real) else None


def _unknown(name: str, variables: dict[str, Declared]) -> str:
    if not name.startswith(PREFIXES):
        return "names start with actuator. or arm. and go on with that FMU's parameter name"
    fmu = next(p for p in PREFIXES if name.startswith(p)).rstrip(".")
    parameters = [n for n, v in variables.items() if v.causality == "parameter" and v.real]
    near = difflib.get_close_matches(name, parameters, n=3)
    hint = f" (did you mean {', '.join(map(repr, near))}?)" if near else ""
    return f"the {fmu} FMU declares no such variable{hint}"
