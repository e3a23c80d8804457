"""The key-path walk that pins the results.json contract (tests/test_examples.py uses it)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from result_contract import key_paths, result_key_paths


def test_tables_nest_lists_of_tables_merge_and_analyses_keep_their_place():
    doc = {
        "system": {"properties": {"modes": [{"f": 1}, {"g": 2}], "w": [1.0, 2.0]}},
        "analyses": [{"kind": "free", "settings": {"duration": 1}, "results": {"x": [0.0]}}],
    }
    assert key_paths(doc) == {
        "system",
        "system.properties",
        "system.properties.modes",
        "system.properties.modes[].f",
        "system.properties.modes[].g",
        "system.properties.w",
        "analyses",
        "analyses[0].kind",
        "analyses[0].settings",
        "analyses[0].settings.duration",
        "analyses[0].results",
        "analyses[0].results.x",
    }
    assert "analyses[0].settings.duration" not in result_key_paths(doc)


def test_a_lost_key_is_seen():
    before = result_key_paths({"analyses": [{"results": {"amplitude": 1, "phase": 0}}]})
    after = result_key_paths({"analyses": [{"results": {"amplitude": 1}}]})
    assert before - after == {"analyses[0].results.phase"}
