"""No two public classes of different packages share a name (issue 16: ``HarmonicResponse``,
``TimeResponse``, ``PointMass`` and ``Spring`` each stood in two places, so that a reader,
a traceback or ``from ... import *`` could not tell which was meant).

The walk reads class definitions with :mod:`ast` (nothing is imported); a class is public
when its name has no leading underscore. Deprecated aliases are module ``__getattr__`` names,
not class definitions, so the old names stay reachable without counting here.
"""

from __future__ import annotations

import ast
import warnings
from collections import defaultdict
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "aerovib"


def public_classes() -> dict[str, set[str]]:
    """Each public class name and the units (``sdof``, ``aero``, ...) that define one."""
    where: dict[str, set[str]] = defaultdict(set)
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).parts
        unit = parts[0].removesuffix(".py")
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                where[node.name].add(unit)
    return where


def test_no_two_packages_define_a_class_of_the_same_name():
    shared = {name: sorted(units) for name, units in public_classes().items() if len(units) > 1}
    assert not shared, f"public classes defined in more than one package: {shared}"


def test_the_walk_sees_the_renamed_classes():
    where = public_classes()
    assert where["GroundSpring"] == {"continuous"} and where["Spring"] == {"mdof"}
    assert where["MDOFHarmonicResponse"] == {"mdof"} and where["HarmonicResponse"] == {"sdof"}


def test_the_old_name_of_the_members_spring_warns_and_gives_the_new_class():
    from aerovib.continuous.member import GroundSpring

    with pytest.warns(DeprecationWarning, match="use aerovib.continuous.member.GroundSpring"):
        from aerovib.continuous.member import Spring
    assert Spring is GroundSpring
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        from aerovib.mdof.system import Spring as MDOFSpring  # the mdof one keeps its name
    assert MDOFSpring is not GroundSpring
