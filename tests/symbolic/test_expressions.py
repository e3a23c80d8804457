"""The whitelist expression parser: what it accepts, what it rejects, and that it runs nothing.

The grammar is docs/model-reference.md (lagrange): numbers, declared names, + - * / ^ **, unary
minus, and sin cos tan exp log sqrt sinh cosh with one positional argument.
"""

import builtins
import inspect
import math

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from aerovib import ModelError
from aerovib.symbolic import expressions
from aerovib.symbolic.expressions import MAX_LENGTH, parse_expression

x, y, m = sympy.symbols("x y m", real=True)
NAMES = {"x": x, "y": y, "m": m}


def parse(text, key="kinetic_energy"):
    return parse_expression(text, NAMES, key)


def message(text, key="kinetic_energy"):
    with pytest.raises(ModelError) as info:
        parse(text, key)
    assert len(info.value.problems) == 1
    return str(info.value)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("m*x^2/2", m * x**2 / 2),
        ("m*x**2/2", m * x**2 / 2),
        ("-x^2", -(x**2)),  # unary minus binds looser than the power
        ("2^3^2", sympy.Integer(512)),  # the power is right-associative
        ("x + y^2", x + y**2),  # '^' is the power, not Python's low-precedence xor
        ("(x + y)^2", (x + y) ** 2),
        ("+x - -y", x + y),
        ("1/2*m*x", m * x / 2),
        ("sin(x)^2 + cos(x)^2", sympy.sin(x) ** 2 + sympy.cos(x) ** 2),
        (
            "tan(x) + exp(y) + log(m) + sqrt(x) + sinh(y) + cosh(y)",
            sympy.tan(x)
            + sympy.exp(y)
            + sympy.log(m)
            + sympy.sqrt(x)
            + sympy.sinh(y)
            + sympy.cosh(y),
        ),
        ("sin(pi/6)", sympy.Rational(1, 2)),
        ("1.5e-3*x", sympy.Float(1.5e-3) * x),
        ("  x\n  + y ", x + y),
    ],
)
def test_accepted(text, expected):
    assert sympy.simplify(parse(text) - expected) == 0


def test_numbers_and_sympy_input():
    assert parse(3) == 3 and parse(0.5) == sympy.Float(0.5)
    # from Python: a sympy expression, its symbols matched to the declared ones by name
    free = sympy.Symbol("x")  # no assumptions: still the declared real x
    assert parse(free**2 + sympy.cos(sympy.Symbol("y"))) == x**2 + sympy.cos(y)
    with pytest.raises(ModelError, match="name 'z' is not declared"):
        parse(sympy.Symbol("z") + 1)
    with pytest.raises(ModelError, match="holds Integral, which is not allowed"):
        parse(sympy.Integral(x, x))


@pytest.mark.parametrize(
    ("text", "rule"),
    [
        ("os", "name 'os' is not declared"),
        ("mm*x", "name 'mm' is not declared (did you mean 'm'?)"),
        ("__import__('os')", "function '__import__' is not allowed"),
        ("__import__('os').system('touch X')", "attribute access ('.') is not allowed"),
        ("x.real", "attribute access ('.') is not allowed"),
        ("(1).__class__", "attribute access ('.') is not allowed"),
        ("lambda: 0", "lambda is not allowed"),
        ("x[0]", "subscripts ('[...]') are not allowed"),
        ("'x'", "strings are not allowed"),
        ("f'{x}'", "strings are not allowed"),
        ("b'x'", "strings are not allowed"),
        ("sin(x=1)", "keyword arguments are not allowed"),
        ("sin(*x)", "'*' unpacking is not allowed"),
        ("sin(x, y)", "sin takes one argument (got 2)"),
        ("sin", "function 'sin' must be called"),
        ("abs(x)", "function 'abs' is not allowed"),
        ("eval('1')", "function 'eval' is not allowed"),
        ("x if y else m", "'if ... else' is not allowed"),
        ("x < y", "comparisons are not allowed"),
        ("x and y", "'and' / 'or' are not allowed"),
        ("not x", "operator 'not' is not allowed"),
        ("~x", "operator '~' is not allowed"),
        ("x % y", "operator '%' is not allowed"),
        ("x // y", "operator '//' is not allowed"),
        ("x @ y", "operator '@' is not allowed"),
        ("x, y", "tuples"),
        ("[x]", "lists are not allowed"),
        ("{x: 1}", "dictionaries are not allowed"),
        ("(y := 1)", "assignment (':=') is not allowed"),
        ("x = 1", "is not a valid expression"),
        ("import os", "is not a valid expression"),
        ("x +", "is not a valid expression"),
        ("1j*x", "complex numbers are not allowed"),
        ("...", "is not allowed"),
        ("True", "is not allowed"),
        ("", "is empty"),
        ("1/0", "division by zero"),
        ("1/(x - x)", "division by zero"),
        ("log(0)", "is not finite"),
        ("sqrt(-1)", "is not real"),
        ("1e999", "is not finite"),
        ("x^1000", "exponent 1000 is too large"),
        ("((2^100)^100)^100", "number too large"),
        ("x\x00", "is not a valid expression"),
        ("x # + y", "'#' is not allowed"),
        ("x) + (y", "closing bracket without an opening one"),
    ],
)
def test_rejected_with_the_key_and_the_rule(text, rule):
    text_of_error = message(text)
    assert text_of_error.startswith("kinetic_energy: ")
    assert rule in text_of_error


def test_limits_on_length_and_depth():
    assert f"at most {MAX_LENGTH}" in message("x+" * MAX_LENGTH + "x")
    assert "nested too deeply" in message("(" * 50 + "x" + ")" * 50)
    assert "nested too deeply" in message("-" * 500 + "x")  # no brackets, a deep tree
    assert "nested too deeply" in message("sin(" * 45 + "x" + ")" * 45)
    assert "nested too deeply" in message("x^" * 200 + "x")
    # a realistic expression is far from the limits
    assert parse("m/2*(x^2 + y^2 + 2*x*y*cos(x - y))") is not None


def test_key_is_named():
    assert message("os", key="generalized_forces.theta").startswith(
        "generalized_forces.theta: name 'os'"
    )


def test_nothing_is_evaluated_as_python(monkeypatch):
    # the parser needs neither eval nor exec: make them explode while it works
    def forbidden(*args, **kwargs):
        raise AssertionError("eval/exec called")

    monkeypatch.setattr(builtins, "eval", forbidden)
    monkeypatch.setattr(builtins, "exec", forbidden)
    assert parse("m*x^2/2 + sin(y)") == m * x**2 / 2 + sympy.sin(y)
    with pytest.raises(ModelError):
        parse("__import__('os').system('echo hi')")
    # and the source never hands text to sympify, parse_expr, eval or exec
    source = inspect.getsource(expressions)
    for name in ("sympify(", "parse_expr(", "eval(", "exec(", "compile("):
        assert name not in source


def _expression(depth):
    """Hypothesis strategy: text and the sympy expression it must parse to."""
    leaves = st.sampled_from(
        [
            ("x", x),
            ("y", y),
            ("m", m),
            ("2", sympy.Integer(2)),
            ("3", sympy.Integer(3)),
            ("0.5", sympy.Float(0.5)),
        ]
    )
    if depth == 0:
        return leaves

    sub = _expression(depth - 1)

    def binary(op):
        sym = {
            "+": sympy.Add,
            "-": lambda a, b: a - b,
            "*": sympy.Mul,
            "/": lambda a, b: a / b,
            "^": lambda a, b: a**b,
        }[op]
        return st.tuples(sub, sub).map(
            lambda ab: (f"({ab[0][0]}){op}({ab[1][0]})", sym(ab[0][1], ab[1][1]))
        )

    calls = st.tuples(st.sampled_from(["sin", "cos", "exp", "sinh", "cosh"]), sub).map(
        lambda fa: (f"{fa[0]}({fa[1][0]})", getattr(sympy, fa[0])(fa[1][1]))
    )
    return st.one_of(
        leaves,
        binary("+"),
        binary("-"),
        binary("*"),
        calls,
        sub.map(lambda a: (f"-({a[0]})", -a[1])),
    )


@settings(max_examples=60, deadline=None)
@given(_expression(3))
def test_property_whitelisted_text_parses_to_the_same_expression(case):
    text, expected = case
    assert parse(text) == expected


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.characters(codec="ascii"), max_size=80))
def test_property_any_text_gives_an_expression_or_a_model_error(text):
    try:
        result = parse(text)
    except ModelError as error:
        assert str(error).startswith("kinetic_energy: ")
    else:
        assert isinstance(result, sympy.Expr)
        assert result.free_symbols <= {x, y, m}


def test_float_literals_keep_their_value():
    assert float(parse("0.1")) == 0.1
    assert math.isclose(float(parse("2.5e3")), 2500.0)


# -- the work is bounded, not only the text --------------------------------------------------


def test_function_calls_nest_at_most_four_deep():
    """exp(exp(...exp(theta_dot)...)) 38 deep: 212 characters, within MAX_LENGTH, whose
    derivatives sympy does not finish."""
    assert parse("sin(cos(exp(sqrt(x))))") is not None
    text = "exp(" * 38 + "x" + ")" * 38
    assert len(text) < MAX_LENGTH
    assert "nests function calls too deeply (more than 4" in message(text)
    assert "nests function calls too deeply" in message("sin(cos(exp(sqrt(log(x)))))")
    assert parse("sin(x) + cos(x) + exp(sin(cos(tan(x))))") is not None  # side by side: fine


def test_derivative_work_counts_terms_as_differentiation_makes_them():
    """exp(exp(x)) = f: the chain rule gives derivatives of 1, 1, 2 and 4 products before
    like terms merge: f1 = f e^x, f2 = f1 e^x + f e^x, f3 = f2 e^x + 2 f1 e^x + f e^x (f1
    counted once, f2 twice); so 8 terms of 2 operations. sin(x) y^2, with x and y both
    variables (Leibniz over the total derivative): 1, 2, 3, 4 terms."""
    ex = sympy.exp(sympy.exp(x))
    assert expressions._derivative_terms(ex, 3, {}) == [1, 1, 2, 4]
    assert expressions.derivative_work(ex) == 8 * 2
    product = sympy.sin(x) * y**2
    assert expressions._derivative_terms(product, 3, {}) == [1, 2, 3, 4]
    third = sympy.diff(ex, x, 3)
    assert len(sympy.Add.make_args(sympy.expand(third))) <= 4  # the estimate bounds it


def test_expensive_expressions_are_refused_before_sympy_differentiates():
    """Twenty sums of five nested sines (749 characters): short text whose derivatives would
    keep ``aerovib check`` busy without end."""
    chains = "+".join(f"sin(sin(sin(sin(x+y*{i}))))" for i in range(20))
    assert "would take too much work to differentiate" in message(chains)
    assert f"at most {expressions.MAX_WORK:,}" in message(chains)
    double_pendulum = (
        "(m+y)/2*x^2*y^2 + m/2*x^2*y^2 + m*x*y*x*y*cos(x-y)"  # the shape of T, a few thousand
    )
    assert expressions.derivative_work(parse(double_pendulum)) < expressions.MAX_WORK / 4


@pytest.mark.parametrize("text", ["(2^100)^40", "x*(2^90)^11*2^100", "1e308*10", "x + 9e307*2"])
def test_numbers_beyond_float64_are_refused(text):
    """(2^100)^40 is exact in sympy and an OverflowError traceback once evaluated in float64."""
    assert "beyond the range of a float64" in message(text)
    assert parse("(2^100)^10") == sympy.Integer(2) ** 1000  # within float64 (1.07e301)


def test_a_system_bounds_the_work_of_all_its_expressions_together():
    """Three expressions each within MAX_WORK, together beyond twice it: refused before
    sympy differentiates any of them."""
    from aerovib.model.loader import loads
    from aerovib.symbolic.lagrange import MAX_TOTAL_WORK

    def chains(c):
        return "+".join(f"sin(sin(sin(theta+phi*{i}+{c})))" for i in range(4))

    names = {n: sympy.Symbol(n, real=True) for n in ("theta", "phi", "theta_dot")}
    given = [f"theta^2 + phi^2 + {chains(1)}", f"theta_dot^2 + {chains(2)}", chains(3)]
    works = [expressions.derivative_work(parse_expression(e, names)) for e in given]
    assert max(works) <= expressions.MAX_WORK < sum(works) and sum(works) > MAX_TOTAL_WORK
    text = f"""
    [system]
    kind = "lagrange"
    coordinates = ["theta", "phi"]
    kinetic_energy = "theta_dot^2/2 + phi_dot^2/2"
    potential_energy = "{given[0]}"
    dissipation = "{given[1]}"
    generalized_forces = {{ theta = "{given[2]}" }}
    """
    with pytest.raises(ModelError, match=r"^m.toml: \[system\]: the energies and forces together"):
        loads(text, source="m.toml")
