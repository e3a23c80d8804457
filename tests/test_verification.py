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


def test_the_areas_appear_in_the_order_of_the_course():
    order = list(dict.fromkeys(c.area for c in CASES))
    assert order == list(AREAS)


def test_a_failing_or_broken_case_is_reported_not_raised():
    wrong = Case("x", "test", "1 + 1", "arithmetic", 3.0, lambda: 1 + 1, 1e-9)
    broken = Case("y", "test", "1 / 0", "arithmetic", 1.0, lambda: 1 / 0, 1e-9, "m")
    outcomes = [verify(wrong), verify(broken)]
    assert [o.passed for o in outcomes] == [False, False]
    assert outcomes[0].error == pytest.approx(1 / 3)
    assert outcomes[1].message == "ZeroDivisionError: division by zero"
    text = manual(outcomes)
    assert "2 cases, 0 passed, 2 failed" in text
    assert (
        "| 2 | test | 1 / 0 | arithmetic | 1 m | — | — | 1.0e-09 rel. | **FAIL** ZeroDivisionError"
        in text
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
    o = verify(Case("z", "test", "zero", "arithmetic", 0.0, lambda: 1e-12, 1e-9))
    assert isinstance(o, Outcome) and o.passed and o.error == 1e-12  # absolute at zero
