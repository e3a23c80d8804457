r"""A safe parser for the expressions of a model file: text in, a sympy expression out.

An expression may hold

- numbers (``2``, ``0.5``, ``1e-3``),
- the declared names (coordinates, their velocities ``q_dot``, parameters, time ``t``) and
  the constant ``pi``,
- ``+ - * /``, powers written ``^`` or ``**`` (``-x^2`` is ``-(x^2)``, ``2^3^2`` is
  ``2^9``), unary minus and parentheses,
- calls of ``sin cos tan exp log sqrt sinh cosh``, each with one positional argument.

Anything else (attribute access, subscripts, strings, lambda, keyword arguments, other
functions, comparisons, ...) is a :class:`~aerovib.errors.ModelError` naming the key and
the rule broken, raised before anything runs. The text is parsed by Python's :mod:`ast`
module (``mode="eval"``, which only builds a tree and executes nothing) and the tree is
walked node by node against a whitelist; each allowed node becomes the matching sympy
object. Text is never given to ``eval``, ``sympify`` or ``parse_expr``. Input is limited
in length (:data:`MAX_LENGTH`), nesting (:data:`MAX_DEPTH`), the nesting of function calls
(:data:`MAX_CALL_DEPTH`), the size of an exponent (:data:`MAX_EXPONENT`) and of an exact
number (:data:`MAX_BITS`, and no larger than a float64 can hold), and in the work its
derivatives would take (:data:`MAX_WORK`, estimated by :func:`derivative_work` before sympy
differentiates), so that no input can make the parser or sympy work for long.

>>> import sympy
>>> x, m = sympy.symbols("x m")
>>> parse_expression("m*x^2/2 + sin(pi/6)", {"x": x, "m": m})
m*x**2/2 + 1/2
>>> parse_expression("__import__('os')", {"x": x}, key="T")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
aerovib.errors.ModelError: T: function '__import__' is not allowed; the functions are cos, ...
"""

from __future__ import annotations

import ast
import functools
import math
import numbers
from collections.abc import Mapping
from typing import Any

import sympy

from ..errors import ModelError, Problem
from ..schema import suggest
from .names import CONSTANT_NAMES, FUNCTION_NAMES, MAX_WORK

__all__ = [
    "CONSTANTS",
    "FUNCTIONS",
    "MAX_BITS",
    "MAX_CALL_DEPTH",
    "MAX_DEPTH",
    "MAX_EXPONENT",
    "MAX_LENGTH",
    "MAX_WORK",
    "check_expression",
    "derivative_work",
    "parse_expression",
]

FUNCTIONS: Mapping[str, Any] = {name: getattr(sympy, name) for name in FUNCTION_NAMES}
"""The functions an expression may call (``log`` is the natural logarithm)."""

CONSTANTS: Mapping[str, sympy.Expr] = {name: getattr(sympy, name) for name in CONSTANT_NAMES}
"""Names every expression knows without a declaration."""

MAX_LENGTH = 2000
"""Longest expression accepted [characters]."""

MAX_DEPTH = 40
"""Deepest nesting of the expression tree accepted (parentheses, powers, calls...)."""

MAX_EXPONENT = 100
"""Largest magnitude of a numeric exponent (``x^100``)."""

MAX_BITS = 4096
"""Largest exact integer (numerator or denominator) an expression may build [bits]."""

MAX_CALL_DEPTH = 4
"""Deepest nesting of function calls (``sin(cos(exp(x)))`` is 3). Each level multiplies the
size of every derivative: ``exp(exp(...))`` 38 deep, a short text, has derivatives too large
for sympy to finish."""

DERIVATIVE_ORDER = 3
"""The order of derivative the work is estimated for: Lagrange's equations differentiate an
energy twice and their linearization once more."""

_FLOAT_MAX_BITS = 1024  # 2^1024 is beyond the largest float64

_FUNCTION_LIST = ", ".join(FUNCTIONS)
_ALLOWED = "numbers, the declared names, + - * / ^ and the functions " + _FUNCTION_LIST
_OPERATORS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "^"}
_CHAINS = ((ast.Add, ast.Sub), (ast.Mult, ast.Div))
_REJECTED = {
    ast.Attribute: "attribute access ('.') is not allowed",
    ast.Subscript: "subscripts ('[...]') are not allowed",
    ast.Lambda: "lambda is not allowed",
    ast.JoinedStr: "strings are not allowed",
    ast.Compare: "comparisons are not allowed",
    ast.BoolOp: "'and' / 'or' are not allowed",
    ast.IfExp: "'if ... else' is not allowed",
    ast.Tuple: "tuples (a comma outside a call) are not allowed",
    ast.List: "lists are not allowed",
    ast.Dict: "dictionaries are not allowed",
    ast.Set: "sets are not allowed",
    ast.Starred: "'*' unpacking is not allowed",
    ast.NamedExpr: "assignment (':=') is not allowed",
    ast.Await: "'await' is not allowed",
    ast.Slice: "slices are not allowed",
}
_BAD_OPERATORS = {
    ast.Mod: "%",
    ast.FloorDiv: "//",
    ast.MatMult: "@",
    ast.BitAnd: "&",
    ast.BitOr: "|",
    ast.BitXor: "^",
    ast.LShift: "<<",
    ast.RShift: ">>",
    ast.Invert: "~",
    ast.Not: "not",
}
# sympy classes a checked expression may hold; Abs and sign arise from sympy itself
# (sqrt(x^2) of a real x is |x|, whose derivative is sign(x)).
_FUNCTION_CLASSES = (
    sympy.sin,
    sympy.cos,
    sympy.tan,
    sympy.exp,
    sympy.log,
    sympy.sinh,
    sympy.cosh,
    sympy.Abs,
    sympy.sign,
)
_NUMBER_CLASSES = (sympy.Integer, sympy.Rational, sympy.Float)
_CONSTANT_CLASSES = (type(sympy.pi), type(sympy.E))


class _Reject(Exception):
    """A broken rule found while walking the tree (becomes a ModelError with the key)."""


def parse_expression(
    text: str | int | float | sympy.Expr,
    names: Mapping[str, sympy.Symbol],
    key: str = "",
) -> sympy.Expr:
    """Parse a model-file expression into sympy, accepting only the whitelist.

    Parameters
    ----------
    text : str or float or sympy.Expr
        The expression: text as written in a model file (``"m*L^2*theta_dot^2/2"``), a plain
        number, or (from Python) a sympy expression, which is checked by
        :func:`check_expression`.
    names : mapping of str to sympy.Symbol
        The declared names and the symbols they stand for.
    key : str, optional
        The key being read, named in every error (``"kinetic_energy"``).

    Returns
    -------
    sympy.Expr
        A real, finite expression in the declared symbols.

    Raises
    ------
    ModelError
        One problem, at ``key``, saying which rule the expression breaks.

    Examples
    --------
    >>> import sympy
    >>> th, L = sympy.symbols("theta L")
    >>> parse_expression("-L*cos(theta)^2", {"theta": th, "L": L})
    -L*cos(theta)**2
    >>> parse_expression("theta.real", {"theta": th}, key="potential_energy")
    Traceback (most recent call last):
    ...
    aerovib.errors.ModelError: potential_energy: attribute access ('.') is not allowed
    """
    try:
        if isinstance(text, sympy.Basic):
            return check_expression(text, names, key)
        if isinstance(text, bool) or not isinstance(text, str | numbers.Real):
            raise _Reject(f"must be an expression (text) or a number (got {type(text).__name__})")
        if isinstance(text, numbers.Real):  # int, float, numpy scalars
            return _number(int(text) if isinstance(text, numbers.Integral) else float(text))
        tree = _parse_text(text)
        return _finish(_Builder(names).build(tree.body, 0))
    except _Reject as error:
        raise ModelError(Problem(key, str(error))) from None


def check_expression(
    expr: sympy.Basic, names: Mapping[str, sympy.Symbol], key: str = ""
) -> sympy.Expr:
    """Check a sympy expression built in Python against the same whitelist.

    Its symbols are matched to the declared names *by name* (so ``sympy.Symbol("theta")``
    stands for the declared ``theta`` whatever its assumptions); the expression may hold
    only numbers, ``pi``, ``E``, sums, products, powers and the listed functions.

    Raises
    ------
    ModelError
        An undeclared symbol or anything outside the whitelist, at ``key``.
    """
    try:
        if not isinstance(expr, sympy.Expr):
            raise _Reject(f"must be an expression (got sympy {type(expr).__name__})")
        for node in sympy.preorder_traversal(expr):
            if isinstance(node, sympy.Symbol):
                if node.name not in names:
                    raise _Reject(_undeclared(node.name, names))
            elif isinstance(node, sympy.Pow):
                _check_power(node.base, node.exp)
            elif not isinstance(
                node,
                _NUMBER_CLASSES
                + _CONSTANT_CLASSES
                + _FUNCTION_CLASSES
                + (sympy.Add, sympy.Mul, sympy.Pow),
            ):
                raise _Reject(f"holds {type(node).__name__}, which is not allowed; use {_ALLOWED}")
        replaced = expr.xreplace(
            {s: names[s.name] for s in expr.free_symbols if isinstance(s, sympy.Symbol)}
        )
        return _finish(replaced)
    except _Reject as error:
        raise ModelError(Problem(key, str(error))) from None


def _parse_text(text: str) -> ast.Expression:
    if len(text) > MAX_LENGTH:
        raise _Reject(f"is too long ({len(text)} characters; at most {MAX_LENGTH})")
    if not text.strip():
        raise _Reject("is empty")
    if "#" in text:
        raise _Reject("'#' is not allowed (there are no comments in an expression)")
    depth = deepest = 0
    for char in text:
        depth += (char in "([{") - (char in ")]}")
        deepest = max(deepest, depth)
        if depth < 0:
            raise _Reject("has a closing bracket without an opening one")
    if deepest > MAX_DEPTH:
        raise _Reject(f"is nested too deeply ({deepest} levels of brackets; at most {MAX_DEPTH})")
    # '^' is the power in a model file; in Python it is a bitwise operator of low precedence.
    # An expression may span lines (a TOML multi-line string): line breaks are spaces.
    source = text.replace("^", "**").replace("\r", " ").replace("\n", " ")
    try:
        tree = ast.parse(source.strip(), mode="eval")
    except SyntaxError as error:
        raise _Reject(f"is not a valid expression ({error.msg})") from None
    except (ValueError, RecursionError, MemoryError):  # null bytes, pathological input
        raise _Reject("is not a valid expression") from None
    return tree


class _Builder:
    """Walks an :mod:`ast` tree, allowing only the whitelisted nodes, building sympy."""

    def __init__(self, names: Mapping[str, sympy.Symbol]):
        self.names = names
        self.calls = 0  # the function calls around the node being built

    def build(self, node: ast.AST, depth: int) -> sympy.Expr:
        if depth > MAX_DEPTH:
            raise _Reject(f"is nested too deeply (more than {MAX_DEPTH} levels)")
        depth += 1
        if isinstance(node, ast.Constant):
            return _number(node.value)
        if isinstance(node, ast.Name):
            return self.name(node.id)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub | ast.UAdd):
                operand = self.build(node.operand, depth)
                return -operand if isinstance(node.op, ast.USub) else operand
            raise _Reject(f"operator '{_BAD_OPERATORS[type(node.op)]}' is not allowed")
        if isinstance(node, ast.BinOp):
            if type(node.op) not in _OPERATORS:
                symbol = _BAD_OPERATORS.get(type(node.op), type(node.op).__name__)
                raise _Reject(f"operator '{symbol}' is not allowed; use {_ALLOWED}")
            level = next((ops for ops in _CHAINS if isinstance(node.op, ops)), None)
            if level is None:  # a power
                left, right = self.build(node.left, depth), self.build(node.right, depth)
                return _arithmetic(node.op, left, right)
            # a + b - c + ... (or a*b/c*...) leans left in the tree: one level, however long
            chain = []
            while isinstance(node, ast.BinOp) and isinstance(node.op, level):
                chain.append((node.op, node.right))
                node = node.left
            result = self.build(node, depth)
            for op, right in reversed(chain):
                result = _arithmetic(op, result, self.build(right, depth))
            return result
        if isinstance(node, ast.Call):
            return self.call(node, depth)
        if type(node) in _REJECTED:
            raise _Reject(_REJECTED[type(node)])
        raise _Reject(f"{type(node).__name__} is not allowed; use {_ALLOWED}")

    def name(self, name: str) -> sympy.Expr:
        if name in self.names:
            return self.names[name]
        if name in CONSTANTS:
            return CONSTANTS[name]
        if name in FUNCTIONS:
            raise _Reject(f"function '{name}' must be called, like {name}(x)")
        raise _Reject(_undeclared(name, self.names))

    def call(self, node: ast.Call, depth: int) -> sympy.Expr:
        if not isinstance(node.func, ast.Name):
            if isinstance(node.func, ast.Attribute):
                raise _Reject(_REJECTED[ast.Attribute])
            raise _Reject(f"only the functions {_FUNCTION_LIST} may be called")
        name = node.func.id
        if name not in FUNCTIONS:
            raise _Reject(f"function '{name}' is not allowed; the functions are {_FUNCTION_LIST}")
        if node.keywords:
            raise _Reject(f"keyword arguments are not allowed (in {name}(...))")
        if any(isinstance(a, ast.Starred) for a in node.args):
            raise _Reject(_REJECTED[ast.Starred])
        if len(node.args) != 1:
            raise _Reject(f"{name} takes one argument (got {len(node.args)})")
        self.calls += 1
        if self.calls > MAX_CALL_DEPTH:
            raise _Reject(
                f"nests function calls too deeply (more than {MAX_CALL_DEPTH}, as in {name}(...))"
            )
        argument = self.build(node.args[0], depth)
        self.calls -= 1
        return _guard(lambda: FUNCTIONS[name](argument))


def _number(value: Any) -> sympy.Expr:
    if isinstance(value, bool) or not isinstance(value, int | float):
        if isinstance(value, str | bytes):
            raise _Reject(_REJECTED[ast.JoinedStr])
        if isinstance(value, complex):
            raise _Reject("complex numbers are not allowed")
        raise _Reject(f"{value!r} is not allowed; use {_ALLOWED}")
    if isinstance(value, int):
        if value.bit_length() > MAX_BITS:
            raise _Reject(f"number too large (more than {MAX_BITS} bits)")
        _check_size(sympy.Integer(value))
        return sympy.Integer(value)
    if not math.isfinite(value):
        raise _Reject(f"number {value!r} is not finite")
    return sympy.Float(value)


def _arithmetic(op: ast.operator, left: sympy.Expr, right: sympy.Expr) -> sympy.Expr:
    if isinstance(op, ast.Pow):
        _check_power(left, right)
        result = _guard(lambda: left**right)
    elif isinstance(op, ast.Add):
        result = _guard(lambda: left + right)
    elif isinstance(op, ast.Sub):
        result = _guard(lambda: left - right)
    elif isinstance(op, ast.Mult):
        result = _guard(lambda: left * right)
    else:
        if right == 0:
            raise _Reject("division by zero")
        result = _guard(lambda: left / right)
    if (
        isinstance(result, sympy.Rational)
        and max(abs(result.p).bit_length(), abs(result.q).bit_length()) > MAX_BITS
    ):
        raise _Reject(f"number too large (more than {MAX_BITS} bits)")
    _check_size(result)
    return result


def _check_size(number: sympy.Expr) -> None:
    """A number the float64 evaluation of the expression could not hold is refused here
    (``(2^100)^40`` is exact in sympy and an OverflowError in numpy). A sum or product is
    checked by the one number sympy keeps in its arguments."""
    if isinstance(number, sympy.Add | sympy.Mul):
        for arg in number.args:
            if arg.is_Number:
                _check_size(arg)
    elif isinstance(number, sympy.Rational) and number != 0:
        magnitude = abs(number.p).bit_length() - abs(number.q).bit_length()
        if magnitude > _FLOAT_MAX_BITS:
            raise _Reject("has a number beyond the range of a float64 (about 1.8e308)")
    elif isinstance(number, sympy.Float) and not math.isfinite(float(number)):
        raise _Reject("has a number beyond the range of a float64 (about 1.8e308)")


def _check_power(base: sympy.Expr, exponent: sympy.Expr) -> None:
    if exponent.is_Number and abs(exponent) > MAX_EXPONENT:
        raise _Reject(f"exponent {exponent} is too large (at most {MAX_EXPONENT} in magnitude)")
    if isinstance(base, sympy.Rational) and isinstance(exponent, sympy.Rational):
        size = max(abs(base.p).bit_length(), abs(base.q).bit_length())
        if size * abs(exponent) > MAX_BITS:
            raise _Reject(f"number too large (more than {MAX_BITS} bits)")


def _guard(build: Any) -> sympy.Expr:
    """Build one sympy node; numeric overflow inside sympy/mpmath is a rejection."""
    try:
        return build()
    except (OverflowError, ValueError, ZeroDivisionError, ArithmeticError, RecursionError):
        raise _Reject("a number in it is out of range") from None


def _finish(expr: sympy.Expr) -> sympy.Expr:
    """Reject what sympy turned into something not real or not finite (1/0, log(0), sqrt(-1)),
    and what would take too long to differentiate."""
    if expr.has(sympy.zoo, sympy.oo, -sympy.oo, sympy.nan):
        raise _Reject("is not finite (a division by zero or the log of zero?)")
    if expr.has(sympy.I):
        raise _Reject("is not real (the square root or log of a negative number?)")
    work = derivative_work(expr)
    if work > MAX_WORK:
        raise _Reject(
            f"would take too much work to differentiate (an estimated {work:,} "
            f"operations for its derivatives; at most {MAX_WORK:,}): write it more simply"
        )
    return expr


@functools.lru_cache(maxsize=256)
def derivative_work(expr: sympy.Expr, order: int = DERIVATIVE_ORDER) -> int:
    """An estimate of the work of differentiating ``expr`` up to ``order`` times.

    The number of terms of each derivative, counted with every symbol a variable, times
    the size of the expression (its operation count). The term counts follow the rules
    of differentiation: a sum adds its terms' counts, a product convolves them (Leibniz),
    a function or power h = g(u) follows h' = g'(u) u', so that
    S_j(h) = sum_{a<j} S_a(h) S_{j-a}(u) (Faa di Bruno, each product counted once: the
    binomial coefficients merge terms). Computed before sympy differentiates anything.

    >>> import sympy
    >>> x = sympy.Symbol("x")
    >>> derivative_work(sympy.exp(sympy.exp(x)))  # (1 + 1 + 2 + 4) terms x 2 operations
    16
    """
    memo: dict[sympy.Basic, list[int]] = {}
    try:
        counts = _derivative_terms(expr, order, memo)
    except RecursionError:
        return MAX_WORK + 1
    return sum(counts) * max(1, int(sympy.count_ops(expr)))


def _derivative_terms(expr: sympy.Basic, k: int, memo: dict[sympy.Basic, list[int]]) -> list[int]:
    """S_0..S_k, the term counts of the derivatives of ``expr`` (see :func:`derivative_work`)."""
    if expr in memo:
        return memo[expr]
    zero = [0] * (k + 1)
    if isinstance(expr, sympy.Symbol):
        out = [1, 1, *zero[2:]] if k >= 1 else [1]
    elif not expr.args:  # a number or a constant
        out = [1, *zero[1:]]
    elif isinstance(expr, sympy.Add):
        out = zero
        for arg in expr.args:
            out = [a + b for a, b in zip(out, _derivative_terms(arg, k, memo), strict=True)]
    elif isinstance(expr, sympy.Mul):
        out = [1, *zero[1:]]
        for arg in expr.args:
            s = _derivative_terms(arg, k, memo)
            out = [sum(out[i] * s[j - i] for i in range(j + 1)) for j in range(k + 1)]
    else:  # a function or a power: h' = g'(u) u', with u the arguments together
        inner = zero
        for arg in expr.args:
            inner = [a + b for a, b in zip(inner, _derivative_terms(arg, k, memo), strict=True)]
        out = [1, *zero[1:]]
        for j in range(1, k + 1):
            out[j] = sum(out[a] * inner[j - a] for a in range(j))
    memo[expr] = out
    return out


def _undeclared(name: str, names: Mapping[str, Any]) -> str:
    return f"name {name!r} is not declared{suggest(name, [*names, *CONSTANTS])}"
