"""The verification manual's cases: each must pass, and the manual shows each one.

The cases, their sources and tolerances live in aerovib.verification; `make verify` writes
docs/verification.md from the same list.
"""

import pytest

from aerovib import verification
from aerovib.verification import CASES, Case, Outcome, main, manual, verify

OUTCOMES: dict[str, Outcome] = {}
"""The outcome of each case, computed once: by its own test, then read by the manual's."""


def verified(case: Case) -> Outcome:
    if case.id not in OUTCOMES:
        OUTCOMES[case.id] = verify(case)
    return OUTCOMES[case.id]


@pytest.mark.xdist_group("verification")  # one worker: the manual's test reuses the outcomes
@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_reference_case(case):
    outcome = verified(case)
    assert outcome.passed, (
        f"{case.problem} ({case.source}): aerovib {outcome.value!r}, reference "
        f"{case.reference!r}, error {outcome.error!r} > {case.tolerance!r} {outcome.message}"
    )


AREAS = {
    "harmonic motion": 5,
    "elements": 5,
    "sdof free": 5,
    "sdof forced": 5,
    "sdof instruments": 3,
    "sdof transient": 5,
    "mdof modes": 10,
    "mdof response": 3,
    "absorbers": 5,
    "strings, rods, shafts": 5,
    "beams": 10,
    "Lagrange (symbolic)": 8,
    "approximate methods": 10,
    "Theodorsen function": 8,
    "typical section": 5,
    "wing": 8,
    "gusts": 5,
    "servo": 2,
}
"""Every area the manual must cover, and the fewest cases each must have."""


def test_the_list():
    assert len(CASES) >= 190
    assert len({c.id for c in CASES}) == len(CASES)
    assert all(c.source and c.problem and c.tolerance >= 0 for c in CASES)
    counts = {area: sum(c.area == area for c in CASES) for area in AREAS}
    assert {area: min(n, AREAS[area]) for area, n in counts.items()} == AREAS
    assert {c.area for c in CASES} == set(AREAS)  # no stray area names
    # no relative tolerance is looser than the loosest published reference (Goland's 1945
    # flutter speed and frequency, 1.5 %)
    loose = [c.id for c in CASES if not c.absolute and c.tolerance > 0.015]
    assert loose == [], loose


EXACT = {"value": "exact", "method": "closed form"}


def arithmetic(**fields) -> Case:
    """A test case (``id="x"``, ``1 == 1``), exact by closed form unless ``fields`` say otherwise."""
    keys = {"id": "x", "area": "test", "problem": "1", "source": "arithmetic", "reference": 1.0}
    return Case(**(keys | {"compute": lambda: 1.0, "tolerance": 1e-9} | EXACT | fields))


def test_every_case_says_whether_its_value_is_exact_or_approximate():
    assert all(c.value in ("exact", "approximate") for c in CASES)
    assert all(isinstance(c.method, str) and c.method.strip() for c in CASES)
    kinds = {c.value for c in CASES}
    assert kinds == {"exact", "approximate"}


def test_the_value_kind_has_no_default_and_is_checked():
    keys = {"id": "x", "area": "test", "problem": "1", "source": "arithmetic", "reference": 1.0}
    with pytest.raises(TypeError, match="value"):
        Case(**keys, compute=lambda: 1.0, tolerance=1e-9)  # type: ignore[call-arg]
    with pytest.raises(ValueError, match="value must be one of"):
        arithmetic(value="close", method="x")
    with pytest.raises(ValueError, match="method must say"):
        arithmetic(method=" ")


def test_every_field_is_a_keyword():
    with pytest.raises(TypeError, match="positional"):
        Case("x", "test", "1", "arithmetic", 1.0, lambda: 1.0, 1e-9, **EXACT)  # type: ignore[misc]


@pytest.mark.parametrize(
    "case_id, value, method",
    [
        ("elements-helical", "exact", "closed form"),  # k = G d^4 / (8 n D^3)
        ("sdof-rayleigh-cantilever", "approximate", "Rayleigh"),  # 33/140 effective mass
        ("rayleigh-cantilever-static", "approximate", "Rayleigh quotient"),
        ("dunkerley-rao-7-1", "approximate", "Dunkerley"),  # a lower bound by design
        ("ritz-cantilever-1", "approximate", "Rayleigh-Ritz"),
        ("iteration-shear-frame-1", "approximate", "matrix iteration"),
        ("forced-coulomb", "exact", "Den Hartog"),  # Den Hartog's exact solution (1931)
        ("forced-coulomb-equivalent-viscous", "approximate", "equivalent viscous"),
        ("beam-clamped-free-1", "exact", "root of the frequency equation"),
        ("beam-fem-pinned", "approximate", "finite elements"),
        ("beam-euler-pinned-pinned", "exact", "closed form"),
        ("beam-euler-clamped-free", "approximate", "finite elements"),
        ("wing-fe-goland-1", "approximate", "finite elements, 40 elements"),
        ("wing-coupled-1", "approximate", "assumed modes 12+12"),
        ("wing-goland-flutter-patil", "approximate", "assumed modes 4+3"),
        ("rod-end-force", "approximate", "modal superposition"),
        ("servo-rfa-section", "approximate", "rational-function fit"),
        ("theodorsen-f-0.1", "exact", "closed form"),
        ("mdof-rao-5-1-w1", "exact", "eigenvalues"),
    ],
)
def test_spot_checks_of_the_value_kind(case_id, value, method):
    case = next(c for c in CASES if c.id == case_id)
    assert (case.value, method in case.method) == (value, True), case.method


def test_the_manual_shows_each_value_kind():
    case = next(c for c in CASES if c.id == "wing-fe-goland-1")
    text = manual([Outcome(case, 48.15, 1e-5, True)])
    assert "| approximate (finite elements, 40 elements) |" in text
    assert "*exact* when" in text and "*approximate* when" in text


def test_the_areas_appear_in_the_order_of_the_course():
    order = list(dict.fromkeys(c.area for c in CASES))
    assert order == list(AREAS)


def test_a_failing_or_broken_case_is_reported_not_raised():
    wrong = arithmetic(problem="1 + 1", reference=3.0, compute=lambda: 1 + 1)
    broken = arithmetic(id="y", problem="1 / 0", compute=lambda: 1 / 0, unit="m")
    outcomes = [verify(wrong), verify(broken)]
    assert [o.passed for o in outcomes] == [False, False]
    assert outcomes[0].error == pytest.approx(1 / 3)
    assert outcomes[1].message == "ZeroDivisionError: division by zero"
    text = manual(outcomes)
    assert "2 cases, 0 passed, 2 failed" in text
    assert (
        "| 2 | test | 1 / 0 | arithmetic | 1 m | — | exact (closed form) | — | 1.0e-09 rel. "
        "| **FAIL** ZeroDivisionError" in text
    )


@pytest.mark.xdist_group("verification")
def test_make_verify_writes_the_manual(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(verification, "verify", verified)  # each case computed once
    path = tmp_path / "verification.md"
    assert main(["--write", str(path)]) == 0
    text = path.read_text()
    assert f"{len(CASES)} cases, {len(CASES)} passed, 0 failed" in text
    assert text.count("| pass |") == len(CASES)
    assert "Left for later" in text
    assert f"{len(CASES)} cases: {len(CASES)} passed" in capsys.readouterr().out


def test_outcome_fields():
    o = verify(arithmetic(id="z", problem="zero", reference=0.0, compute=lambda: 1e-12))
    assert isinstance(o, Outcome) and o.passed and o.error == 1e-12  # absolute at zero
