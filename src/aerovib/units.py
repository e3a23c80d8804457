"""Quantities at the edges: a number (SI) or ``"value unit"`` in, an SI float out.

aerovib keeps one pint registry (:func:`registry`, also ``ureg``) for the whole package,
built the first time a unit other than the key's own SI unit is read: plain numbers and
values such as ``"2 kg"`` for a mass never import pint (:func:`written_in_si`). Every public
function and every model-file key declares the *dimension* it expects; :func:`to_si` checks
the unit against it and returns a float in SI units.

A ``"value unit"`` string is read by aerovib's own small grammar (:func:`parse_quantity`):
a number, then unit names joined by ``*``, ``/``, ``·`` or a space, with parentheses and
bounded integer exponents. pint only looks up each unit name; it never evaluates the text,
so ``"5 N/m^9^9^9"`` is refused at once and ``"(2 + 3) * kg / 5"`` is not a quantity.

A dimensionless key (a damping ratio) takes a plain number or a ratio (``"5 %"``), not an
angle, although pint counts the radian as dimensionless; an angle key takes an angle.

Angular frequency needs care. pint treats the radian as dimensionless and the hertz as
``1/s``, so it would turn ``"10 Hz"`` into 10 rad/s. Here a frequency given in a hertz unit
is cycles per second and becomes ``2 pi f`` rad/s; ``rpm`` (revolutions per minute) and
``cycle/s`` already carry their ``2 pi`` in pint and convert as they are.

>>> to_si("4 kN/m", "stiffness")
4000.0
>>> round(to_si("10 Hz", "frequency"), 6)
62.831853
>>> round(to_si("60 rpm", "frequency"), 6)
6.283185
>>> to_si(3, "mass")
3.0
"""

from __future__ import annotations

import functools
import math
import numbers
import re
import shutil
import sys
import threading
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Annotated, Any

from pydantic import BeforeValidator, ValidationInfo, WithJsonSchema
from pydantic_core import PydanticCustomError

from .errors import ModelError, Problem

if TYPE_CHECKING:
    import pint

__all__ = [
    "DIMENSIONS",
    "Dimension",
    "dimension_text",
    "engineering",
    "format_value",
    "parse_quantity",
    "prefixed",
    "quantity",
    "registry",
    "shown",
    "to_base_si",
    "to_base_si_with_unit",
    "to_si",
    "ureg",
    "written_in_si",
]


def registry() -> pint.UnitRegistry:
    """The one unit registry of aerovib, built on first use: importing pint and building its
    registry is the largest start-up cost (``benchmarks/bench_startup.py``), which a model of
    plain numbers, or of values in their keys' SI units, never pays.

    ``aerovib.units.ureg`` is the same object. pint spells a revolution ``revolution`` or
    ``turn``; ``rev`` is added, so that ``"1750 rev/min"`` reads as ``"1750 rpm"`` does.
    """
    with _REGISTRY_LOCK:  # two threads asking first must not build two registries
        return _build_registry()


_REGISTRY_LOCK = threading.Lock()


@functools.cache
def _build_registry() -> pint.UnitRegistry:
    pint = _import_pint()
    reg = _cached_registry(pint)
    try:
        reg.get_name("rev")
    except pint.UndefinedUnitError:
        reg.define("@alias revolution = rev")
    return reg


def _import_pint() -> Any:
    """pint, imported without its optional dask support when dask is not loaded yet: aerovib
    makes no dask arrays of quantities, and ``pint.compat`` would import ``dask.base``."""
    if "pint" in sys.modules or "dask" in sys.modules:
        import pint

        return pint
    sys.modules["dask"] = None  # type: ignore[assignment]  # find_spec("dask") -> None
    try:
        import pint
    finally:
        del sys.modules["dask"]
    return pint


def _cached_registry(pint: Any) -> pint.UnitRegistry:
    """A new registry, its definitions file parsed once per machine: pint's own disk cache, in
    aerovib's cache folder. A cache that cannot be made or read (a read-only home, a file
    half written by another process) is removed and the registry built without it."""
    folder = None
    try:
        import platformdirs  # a dependency of pint

        cache = platformdirs.user_cache_path("aerovib", appauthor=False)
        folder = cache / f"pint-{pint.__version__}"
        return pint.UnitRegistry(cache_folder=folder)
    except Exception:
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)
        return pint.UnitRegistry()


ureg: pint.UnitRegistry  # annotation only: the module __getattr__ builds it when first used


def __getattr__(name: str) -> Any:
    """``ureg``: the registry, built when it is first asked for (PEP 562)."""
    if name == "ureg":
        return registry()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# -- echoing values in messages --------------------------------------------------------------

SHOWN_LENGTH = 80
"""An echoed value is cut to about this many characters (a 1 MB value is never echoed)."""


def shown(value: Any, limit: int = SHOWN_LENGTH) -> str:
    """``repr(value)``, cut to ``limit`` characters with ``...`` and the full length.

    >>> shown("x" * 1000, limit=24)
    "'xxxxxxxxxxxxxxxxx... (1000 characters)"
    """
    if isinstance(value, str) and len(value) > 4 * limit:  # repr of a huge string is itself huge
        text = repr(value[: 2 * limit])
        length = len(value)
    else:
        try:
            text = repr(value)
        except Exception:  # a value whose repr fails still gets a message
            text = f"<{type(value).__name__}>"
        length = len(value) if isinstance(value, str) else len(text)
    if len(text) <= limit:
        return text
    return f"{text[: limit - 6]}... ({length} characters)"


def _show(value: Any) -> str:
    """A value as the user wrote it: a string bare, anything else as repr, both cut short."""
    if isinstance(value, str):
        text = shown(value)
        return text[1:-1] if text.startswith(("'", '"')) and text[-1] == text[0] else text
    return shown(value)


# -- dimensions ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a key may hold: its name, SI unit and a description."""

    name: str
    si_unit: str
    label: str

    @property
    def dimensionality(self) -> Any:
        return _dimensionality(self.si_unit)


@functools.cache
def _dimensionality(si_unit: str) -> Any:
    return registry().parse_units(si_unit).dimensionality if si_unit else {}


DIMENSIONS: dict[str, Dimension] = {
    d.name: d
    for d in [
        Dimension("dimensionless", "", "dimensionless number"),
        Dimension("angle", "rad", "angle"),
        Dimension("mass", "kg", "mass"),
        Dimension("length", "m", "length"),
        Dimension("time", "s", "time"),
        Dimension("frequency", "rad/s", "angular frequency"),
        Dimension("velocity", "m/s", "velocity"),
        Dimension("acceleration", "m/s^2", "acceleration"),
        Dimension("force", "N", "force"),
        Dimension("torque", "N*m", "torque"),
        Dimension("impulse", "N*s", "impulse"),
        Dimension("stiffness", "N/m", "stiffness"),
        Dimension("rotational_stiffness", "N*m/rad", "rotational stiffness"),
        Dimension("damping", "N*s/m", "damping coefficient"),
        Dimension("rotational_damping", "N*m*s/rad", "rotational damping coefficient"),
        Dimension("inertia", "kg*m^2", "mass moment of inertia"),
        Dimension("modulus", "Pa", "modulus (pressure)"),
        Dimension("area", "m^2", "area"),
        Dimension("second_moment", "m^4", "second moment of area"),
        Dimension("density", "kg/m^3", "density"),
        Dimension("mass_per_length", "kg/m", "mass per unit length"),
        Dimension("mass_length", "kg*m", "mass times length"),
        Dimension("flexural_rigidity", "N*m^2", "rigidity (EI or GJ)"),
    ]
}

RULES = {
    "positive": ("must be positive", lambda x: x > 0),
    "nonnegative": ("must not be negative", lambda x: x >= 0),
    "nonzero": ("must not be zero", lambda x: x != 0),
}

# -- the grammar of "value unit" -------------------------------------------------------------
#
#   quantity := number [unit]                 number: 12, -1.5, .5, 2e-3 (no nan, no inf)
#   unit     := term (("*" | "/" | "·" | " ") term)*      left to right, as pint reads it
#   term     := factor [("^" | "**") integer | superscript]      one exponent, never chained
#   factor   := name | "1" | "(" unit ")"
#
# A name is looked up in pint on its own (with its SI prefix: "kN", "µm"); the expression is
# combined here, so pint never evaluates text. Exponents are integers of at most
# MAX_EXPONENT in magnitude, also once combined, and parentheses nest at most MAX_DEPTH deep.

MAX_LENGTH = 100
"""The longest ``"value unit"`` string read [characters]."""
MAX_EXPONENT = 12
"""The largest exponent, written or combined, of a unit in a unit expression."""
MAX_DEPTH = 4
"""The deepest nesting of parentheses in a unit expression."""

_NUMBER = re.compile(r"\s*([+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)")
_TOKEN = re.compile(
    r"(?P<space>\s+)|(?P<name>%|[A-Za-z_°µμΩÅ][A-Za-z0-9_°µμΩÅ]*)|(?P<power>\*\*|\^)"
    r"|(?P<times>[*·⋅×])|(?P<divide>/)|(?P<open>\()|(?P<close>\))"
    r"|(?P<integer>[+-]?\d+)|(?P<superscript>⁻?[⁰¹²³⁴⁵⁶⁷⁸⁹]+)"
)
_SUPERSCRIPTS = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")

Units = tuple[tuple[str, int], ...]
"""A parsed unit expression: (pint name, exponent) pairs, each name once, sorted."""


class _UnitSyntax(Exception):
    """Why a unit expression is not one (the text after "is not a unit: ")."""


class _UnitParser:
    """Recursive descent over the tokens of a unit expression (see the grammar above)."""

    def __init__(self, text: str):
        self.tokens: list[tuple[str, str]] = []
        position = 0
        while position < len(text):
            match = _TOKEN.match(text, position)
            if not match:
                raise _UnitSyntax(f"unexpected {text[position]!r}")
            kind = match.lastgroup or ""
            self.tokens.append((kind, match.group()))
            position = match.end()
        # drop blanks, but keep a blank between two factors as a product
        kept: list[tuple[str, str]] = []
        for i, (kind, token) in enumerate(self.tokens):
            if kind != "space":
                kept.append((kind, token))
                continue
            before = kept[-1][0] if kept else ""
            after = self.tokens[i + 1][0] if i + 1 < len(self.tokens) else ""
            if before in ("name", "integer", "close", "superscript") and after in (
                "name",
                "open",
                "integer",
            ):
                kept.append(("times", " "))
        self.tokens = kept
        self.at = 0

    def peek(self) -> str:
        return self.tokens[self.at][0] if self.at < len(self.tokens) else ""

    def take(self) -> str:
        token = self.tokens[self.at][1]
        self.at += 1
        return token

    def parse(self) -> dict[str, int]:
        if not self.tokens:
            raise _UnitSyntax("empty")
        found = self.expression(0)
        if self.at < len(self.tokens):
            raise _UnitSyntax(f"unexpected {self.tokens[self.at][1]!r}")
        return found

    def expression(self, depth: int) -> dict[str, int]:
        found = self.term(depth)
        while self.peek() in ("times", "divide"):
            sign = -1 if self.take() == "/" else 1
            found = _combine(found, self.term(depth), sign)
        return found

    def term(self, depth: int) -> dict[str, int]:
        found = self.factor(depth)
        kind = self.peek()
        if kind in ("power", "superscript"):
            exponent = self.exponent()
            if self.peek() in ("power", "superscript"):
                raise _UnitSyntax("chained exponents (a^b^c) are not allowed")
            found = _combine({}, found, exponent)
        return found

    def exponent(self) -> int:
        if self.peek() == "superscript":
            text = self.take().translate(_SUPERSCRIPTS)
        else:
            self.take()
            parenthesized = self.peek() == "open"
            if parenthesized:
                self.take()
            if self.peek() != "integer":
                raise _UnitSyntax("an exponent must be an integer")
            text = self.take()
            if parenthesized:
                if self.peek() != "close":
                    raise _UnitSyntax("an exponent must be an integer")
                self.take()
        if len(text.lstrip("+-")) > 3 or abs(int(text)) > MAX_EXPONENT:
            raise _UnitSyntax(f"exponents are at most {MAX_EXPONENT} in magnitude")
        return int(text)

    def factor(self, depth: int) -> dict[str, int]:
        kind = self.peek()
        if kind == "name":
            return {self.take(): 1}
        if kind == "integer":
            if self.take() != "1":
                raise _UnitSyntax("a number inside a unit can only be 1 (as in 1/s)")
            return {}
        if kind == "open":
            if depth >= MAX_DEPTH:
                raise _UnitSyntax(f"parentheses nest at most {MAX_DEPTH} deep")
            self.take()
            found = self.expression(depth + 1)
            if self.peek() != "close":
                raise _UnitSyntax("unbalanced parentheses")
            self.take()
            return found
        if not kind:
            raise _UnitSyntax("it ends too early")
        raise _UnitSyntax(f"unexpected {self.tokens[self.at][1]!r}")


def _combine(left: dict[str, int], right: dict[str, int], factor: int) -> dict[str, int]:
    """``left * right**factor``, refusing a combined exponent beyond MAX_EXPONENT."""
    out = dict(left)
    for name, exponent in right.items():
        total = out.get(name, 0) + factor * exponent
        if abs(total) > MAX_EXPONENT:
            raise _UnitSyntax(f"exponents are at most {MAX_EXPONENT} in magnitude")
        out[name] = total
    return {name: e for name, e in out.items() if e}


@functools.lru_cache(maxsize=4096)
def _grammar(text: str) -> tuple[float, Units | None]:
    """``"4 kN/m"`` -> ``(4.0, (("kN", 1), ("m", -1)))``; no unit -> ``(4.0, None)``.

    Raises ModelError (without key or value) when ``text`` does not follow the grammar.
    """
    if len(text) > MAX_LENGTH:
        raise ModelError(f"is too long for a number with a unit (at most {MAX_LENGTH} characters)")
    match = _NUMBER.match(text)
    if not match:
        raise ModelError("must be a number with an optional unit, like '4 kN/m'")
    number = float(match.group(1))
    unit_text = text[match.end() :].strip()
    if not unit_text:
        return number, None
    try:
        found = _UnitParser(unit_text).parse()
    except _UnitSyntax as why:
        raise ModelError(f"{shown(unit_text)} is not a unit: {why}") from None
    return number, tuple(sorted(found.items()))


@functools.lru_cache(maxsize=1024)
def _pint_unit(units: Units) -> pint.Unit:
    """The pint unit of a parsed expression: each name looked up alone, then combined."""
    reg = registry()
    unit = reg.Unit("")
    for name, exponent in units:
        try:
            unit = unit * reg.Unit(name) ** exponent
        except Exception:  # pint raises several kinds for a name it lacks
            raise ModelError(f"unknown unit {name!r}") from None
    return unit


def parse_quantity(text: str) -> tuple[float, pint.Unit | None]:
    """A ``"value unit"`` string read by aerovib's grammar: the number and its pint unit.

    The only route from text to a quantity. Names are looked up in pint one at a time;
    exponents are bounded integers; nothing is evaluated.

    >>> parse_quantity("4 kN/m")
    (4.0, <Unit('kilonewton / meter')>)
    >>> parse_quantity("2.5")
    (2.5, None)

    Raises
    ------
    ModelError
        Not a number, not a unit expression, an unknown unit name, or an exponent beyond
        :data:`MAX_EXPONENT`; the message ends with the text given (shortened).
    """
    try:
        number, units = _grammar(text)
        return number, (None if units is None else _pint_unit(units))
    except ModelError as error:
        raise ModelError(f"{error.problems[0].message} (got {shown(text)})") from None


def _is_pint_quantity(value: Any) -> bool:
    pint = sys.modules.get("pint")  # no pint loaded: the value cannot be a pint Quantity
    return pint is not None and isinstance(value, pint.Quantity)


def _parse(value: Any, dim: Dimension | None) -> float:
    """Convert ``value`` to SI for ``dim`` (None: any dimension, in SI base units); raise
    ModelError (without key) if it cannot."""
    if isinstance(value, bool) or value is None:
        raise ModelError(f"must be a number or a string 'value unit' (got {shown(value)})")
    if isinstance(value, numbers.Real):  # int, float and numpy scalars
        try:
            number = float(value)
        except OverflowError:  # an int beyond float64
            raise ModelError(f"must be finite (got {shown(value)})") from None
    elif _is_pint_quantity(value):
        number = _convert(value, dim, repr_=_show(str(value)))
    elif isinstance(value, str) and (own := _in_own_si_unit(value, dim)) is not None:
        number = own  # in the key's own SI unit: no pint
    elif isinstance(value, str):
        magnitude, unit = parse_quantity(value)
        if unit is None:
            number = magnitude
        else:
            number = _convert(registry().Quantity(magnitude, unit), dim, repr_=_show(value))
    else:
        raise ModelError(
            f"must be a number or a string 'value unit' (got {type(value).__name__} {shown(value)})"
        )
    if not math.isfinite(number):
        raise ModelError(f"must be finite (got {shown(value)})")
    return number


def written_in_si(value: Any, dimension: str) -> bool:
    """Whether ``value`` is a ``"value unit"`` string in the SI unit of ``dimension`` (its
    factors in any order), which :func:`to_si` reads without pint.

    >>> written_in_si("2 N/m", "stiffness"), written_in_si("2 N/m", "rotational_stiffness")
    (True, False)
    """
    return isinstance(value, str) and _in_own_si_unit(value, DIMENSIONS[dimension]) is not None


def _in_own_si_unit(text: str, dim: Dimension | None) -> float | None:
    """The number of ``text`` when its unit is the SI unit of ``dim`` (its factors in any order:
    ``"2 m N"`` for a torque in N*m), which needs no conversion and so no pint; else None.

    A model written in SI units loads without importing pint (0.3 s of a start-up). A text
    the grammar refuses is None here too: :func:`parse_quantity` then says why.

    >>> stiffness = DIMENSIONS["stiffness"]
    >>> _in_own_si_unit("4 N/m", stiffness), _in_own_si_unit("4 kN/m", stiffness)
    (4.0, None)
    """
    if dim is None or not dim.si_unit:
        return None
    try:
        number, units = _grammar(text)
    except ModelError:
        return None
    return number if units is not None and units == _grammar("1 " + dim.si_unit)[1] else None


def _convert(q: pint.Quantity, dim: Dimension | None, repr_: str) -> float:
    import pint

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # an overflow is caught below
            return _convert_checked(q, dim, repr_)
    except OverflowError:
        raise ModelError(f"is out of the range of a float64 in SI units (got {repr_})") from None
    except pint.PintError:  # an offset unit (degC) in a product, and the like
        raise ModelError(f"cannot be converted to SI (got {repr_})") from None


def _convert_checked(q: pint.Quantity, dim: Dimension | None, repr_: str) -> float:
    radians = _radian_power(q.units)
    if dim is None:
        magnitude = float(q.to_base_units().magnitude)
        return magnitude * _hertz_factor(q)
    if dim.name == "dimensionless":
        # pint counts the radian as dimensionless; a ratio here is a number or a percent
        if not q.dimensionless:
            raise ModelError(f"must be dimensionless (got {repr_})")
        if radians:
            raise ModelError(
                f"must be dimensionless, not an angle: a plain number or a percent (got {repr_})"
            )
        return float(q.to("").magnitude)
    if q.dimensionality != dim.dimensionality or (dim.name == "angle" and radians != 1):
        raise ModelError(f"must be {dimension_text(dim.name)} or a compatible unit (got {repr_})")
    magnitude = float(q.to(dim.si_unit).magnitude)
    return magnitude * _hertz_factor(q) if dim.name == "frequency" else magnitude


@functools.lru_cache(maxsize=1024)
def _radian_power(unit: pint.Unit) -> int:
    """The power of the radian in ``unit`` reduced to root units (deg: 1, %: 0, rpm: 1)."""
    reg = registry()
    _, root = reg.get_root_units(unit)
    return int(dict(reg.Quantity(1, root).unit_items()).get("radian", 0))


def _hertz_factor(q: pint.Quantity) -> float:
    """pint's 2 pi trap: hertz is cycles per second here, not radians per second."""
    factor = 1.0
    for name, exponent in q.unit_items():
        if name.endswith("hertz"):
            factor *= (2 * math.pi) ** exponent
    return factor


def dimension_text(dimension: str) -> str:
    """A dimension as messages name it, with its article and SI unit.

    >>> dimension_text("angle"), dimension_text("stiffness")
    ('an angle in rad', 'a stiffness in N/m')
    """
    d = DIMENSIONS[dimension]
    article = "an" if d.label[0] in "aeiou" else "a"
    return f"{article} {d.label} in {d.si_unit.replace('*', ' ')}"


def to_si(value: Any, dimension: str, key: str = "", rule: str | None = None) -> float:
    """Convert a number (taken as SI) or a ``"value unit"`` string to an SI float.

    Parameters
    ----------
    value : float or str or pint.Quantity
        ``4000``, ``"4 kN/m"`` or ``ureg.Quantity(4, "kN/m")``.
    dimension : str
        A key of :data:`DIMENSIONS`, e.g. ``"stiffness"``.
    key : str, optional
        The key being read, named in the error message.
    rule : {"positive", "nonnegative", "nonzero"}, optional
        A sign rule the value must satisfy.

    Raises
    ------
    ModelError
        Unknown unit, wrong dimension, not finite, or the rule broken.
    """
    try:
        number = _parse(value, DIMENSIONS[dimension])
        if rule is not None:
            text, ok = RULES[rule]
            if not ok(number):
                raise ModelError(f"{text} (got {_show(value)})")
    except ModelError as error:
        raise ModelError([Problem(key, p.message) for p in error.problems]) from None
    return number


def to_base_si(value: Any, key: str = "") -> float:
    """A number (SI) or ``"value unit"`` of any dimension, as a float in SI base units.

    For inputs whose dimension is not known in advance (the parameters of a Lagrangian).
    Angles become radians, ``"10 Hz"`` becomes 2 pi 10 and ``"60 rpm"`` 2 pi.

    >>> to_base_si("9.81 m/s^2"), round(to_base_si("90 deg"), 12), to_base_si(2)
    (9.81, 1.570796326795, 2.0)
    >>> round(to_base_si("1 Hz"), 12), to_base_si("2 kN m")
    (6.28318530718, 2000.0)
    """
    try:
        return _parse(value, None)
    except ModelError as error:
        raise ModelError([Problem(key, p.message) for p in error.problems]) from None


def to_base_si_with_unit(value: Any, key: str = "") -> tuple[float, str]:
    """:func:`to_base_si` and the SI unit of the value's dimension (``""`` for a number).

    The unit is the SI unit of the first dimension of :data:`DIMENSIONS` that matches
    (``"rad"`` for an angle), else pint's base units.

    >>> to_base_si_with_unit("30 mm"), to_base_si_with_unit(2.0)
    ((0.03, 'm'), (2.0, ''))
    >>> to_base_si_with_unit("2 kN m")[1], to_base_si_with_unit("90 deg")[1]
    ('N*m', 'rad')
    """
    number = to_base_si(value, key)
    if not isinstance(value, str) and not _is_pint_quantity(value):
        return number, ""
    unit = parse_quantity(value)[1] if isinstance(value, str) else value.units
    return number, "" if unit is None else _si_unit_name(unit)


@functools.lru_cache(maxsize=256)
def _si_unit_name(unit: pint.Unit) -> str:
    if unit.dimensionless:
        return "rad" if _radian_power(unit) == 1 else ""
    for dim in DIMENSIONS.values():
        if dim.si_unit and unit.dimensionality == dim.dimensionality:
            return dim.si_unit
    return f"{registry().Quantity(1, unit).to_base_units().units:~C}".replace("**", "^")


def format_value(value: float | None, unit: str = "", digits: int = 6) -> str:
    """Format an SI value for a table: ``format_value(12.5, "rad/s") == '12.5 rad/s'``."""
    if value is None:
        return "—"
    if isinstance(value, bool | str):
        return str(value)
    text = f"{value:.{digits}g}"
    return f"{text} {unit}".strip()


PREFIXES = {-12: "p", -9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G", 12: "T"}
"""The SI prefixes :func:`engineering` uses (powers of 1000)."""

PREFIXED_UNITS = frozenset({"m", "s", "N", "Pa", "Hz", "J", "W", "rad"})
"""Units that take a prefix when they lead a unit (``N/m`` becomes ``kN/m``), unless raised to
a power (``m^4``) or, for ``rad``, divided (``rad/s`` is left as it is)."""

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_UNIT_HEAD = re.compile(r"([A-Za-z]+)(.*)")


def engineering(value: Any, unit: str = "", digits: int = 4) -> str:
    """A value for a person to read: ``digits`` significant digits and an SI prefix.

    No prefix between 0.1 and 1000; below 0.1, the prefix that gives 0.1 to 100 (as a
    drawing gives a length in mm: 0.397 mm, 39.7 mm); from 1000, the one that gives 1 to
    1000 (1.5 kN). Only the units of :data:`PREFIXED_UNITS` take a prefix; other numbers far
    from 1 are written as a power of ten. ``None`` is ``"—"``, text and booleans are as given.

    >>> engineering(0.000397316, "m"), engineering(38982.05, "Pa"), engineering(183.2596, "rad/s")
    ('0.3973 mm', '38.98 kPa', '183.3 rad/s')
    >>> engineering(82840.0, "N/m"), engineering(7.477e-07), engineering(3), engineering(0.0, "m")
    ('82.84 kN/m', '7.477×10⁻⁷', '3', '0 m')
    """
    if value is None:
        return "—"
    if isinstance(value, bool | str) or not isinstance(value, numbers.Real):
        return str(value)
    if isinstance(value, numbers.Integral):
        return f"{int(value)} {unit}".strip()
    x = float(value)
    if not math.isfinite(x) or x == 0.0:
        return f"{'0' if x == 0.0 else x} {unit}".strip()
    scale, shown = prefixed(x, unit)
    return f"{_significant(x / scale, digits)} {shown}".strip()


def prefixed(value: float, unit: str) -> tuple[float, str]:
    """The SI prefix :func:`engineering` gives ``value``: its scale and the prefixed unit
    (a table column takes that of its largest value).

    >>> prefixed(0.000397, "m"), prefixed(38982.0, "Pa"), prefixed(0.000397, "rad/s")
    ((0.001, 'mm'), (1000.0, 'kPa'), (1.0, 'rad/s'))
    """
    match = _UNIT_HEAD.fullmatch(unit.strip())
    x = abs(float(value))
    if not match or match[1] not in PREFIXED_UNITS or match[2].startswith("^"):
        return 1.0, unit
    if (match[1] == "rad" and match[2]) or not math.isfinite(x) or x == 0.0:
        return 1.0, unit
    power = 0
    if x >= 1000.0:
        power = 3 * math.floor(math.log10(x) / 3)
    elif x < 0.1:
        power = 3 * math.floor((math.log10(x) + 1) / 3)
    power = max(min(power, 12), -12)
    return 10.0**power, f"{PREFIXES[power]}{match[1]}{match[2]}"


def _significant(x: float, digits: int) -> str:
    """``x`` to ``digits`` significant digits, trailing zeros dropped; a power of ten outside
    1e-4 to 1e6."""
    exponent = math.floor(math.log10(abs(x)))
    rounded = float(f"{x:.{digits - 1}e}")
    if rounded != 0.0:
        exponent = math.floor(math.log10(abs(rounded)))
    if -4 <= exponent < 6:
        text = f"{rounded:.{max(digits - 1 - exponent, 0)}f}"
        return text.rstrip("0").rstrip(".") if "." in text else text
    mantissa = f"{rounded / 10.0**exponent:.{digits - 1}f}".rstrip("0").rstrip(".")
    return f"{mantissa}×10{str(exponent).translate(_SUPERSCRIPT)}"


@dataclass(frozen=True)
class QuantitySpec:
    """Metadata attached to a quantity field: its dimension and rule (read by the docs)."""

    dimension: str
    rule: str | None = None
    rotational: str | None = None


def quantity(dimension: str, rule: str | None = None, *, rotational: str | None = None) -> Any:
    """An annotated float type for a pydantic field holding a quantity.

    ``mass: quantity("mass", "positive")`` accepts ``10``, ``"10 kg"`` or ``"22 lb"`` and
    stores the SI float; a wrong unit, sign or non-finite value is a validation error whose
    message states the rule and the value given. With ``rotational="angle"`` the field takes
    that dimension instead when the validation context says ``coordinate = "rotation"``
    (an initial displacement of a rotational system is an angle).
    """
    spec = QuantitySpec(dimension, rule, rotational)

    def validate(value: Any, info: ValidationInfo) -> float:
        context = info.context or {}
        dim = rotational if rotational and context.get("coordinate") == "rotation" else dimension
        try:
            return to_si(value, dim, rule=rule)
        except ModelError as error:
            raise PydanticCustomError(
                "aerovib", "{msg}", {"msg": error.problems[0].message}
            ) from None

    unit = DIMENSIONS[dimension].si_unit
    schema = {"type": ["number", "string"], "x-dimension": dimension, "x-unit": unit}
    return Annotated[float, BeforeValidator(validate), WithJsonSchema(schema), spec]
