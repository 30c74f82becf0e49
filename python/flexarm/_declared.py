"""What an FMU declares of its variables, read from the modelDescription.xml packaged in the
very file a run uses (FMI 2.0 or 3.0): each parameter's default and range come from the
FMU's own declaration, never from a copy here."""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass
from pathlib import Path

#: The element names of real variables: FMI 2.0's and FMI 3.0's.
REALS = ("Real", "Float64", "Float32")


@dataclass(frozen=True)
class Declared:
    """One scalar variable as declared: its range is (-inf, inf) where it declares none."""

    causality: str
    kind: str
    start: float | None
    min: float
    max: float

    @property
    def real(self) -> bool:
        return self.kind in REALS


def declared(path) -> dict[str, Declared]:
    """The scalar variables of the FMU at `path` by name (an FMI 3.0 array as `name[1]`, …,
    the names runs use). Read once per file version."""
    path = Path(path).resolve()
    return _read(str(path), path.stat().st_mtime_ns)


@functools.lru_cache(maxsize=16)
def _read(path: str, _mtime: int) -> dict[str, Declared]:
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    types = {t.get("name"): t for t in root.iterfind("TypeDefinitions/*")}
    variables = {}
    for node in root.find("ModelVariables"):
        variables.update(_scalars(node, types))
    return variables


def _scalars(node, types: dict) -> dict[str, Declared]:
    """The scalars of one variable element: FMI 2.0's ScalarVariable holds its type as a child
    element, FMI 3.0's element is its type and may be an array."""
    typed = node[0] if node.tag == "ScalarVariable" else node
    kind = typed.tag
    declared_type = types.get(typed.get("declaredType"))
    if declared_type is not None and declared_type.tag == "SimpleType":
        declared_type = declared_type[0]   # FMI 2.0: <SimpleType><Real min=…/></SimpleType>

    def bound(name: str, default: float) -> float:
        text = typed.get(name) or (declared_type.get(name) if declared_type is not None else None)
        return float(text) if text is not None and kind in REALS else default

    starts = (typed.get("start") or "").split() or [None]
    size = _size(typed)
    if size is None:
        return {}                          # an array sized by a structural parameter
    if len(starts) == 1:
        starts = starts * size
    names = [node.get("name")] if typed.find("Dimension") is None else [
        f"{node.get('name')}[{i}]" for i in range(1, size + 1)]
    return {name: Declared(node.get("causality", "local"), kind,
                           float(s) if s is not None and kind in REALS else None,
                           bound("min", -math.inf), bound("max", math.inf))
            for name, s in zip(names, starts)}


def _size(typed) -> int | None:
    """How many scalars the element holds: 1, the product of its fixed dimensions, or None."""
    size = 1
    for d in typed.iterfind("Dimension"):
        if d.get("start") is None:
            return None
        size *= int(d.get("start"))
    return size
