"""The results.json contract: the key paths every shipped example produces.

``tests/contract/result_keys.json`` is a snapshot of the key paths of ``aerovib run EXAMPLE
--json`` for every example. The test in ``tests/test_examples.py`` fails on any key path that a
change loses (new keys are welcome). After adding an example or a key on purpose, refresh it:

    python tests/contract/result_contract.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

SNAPSHOT = Path(__file__).with_name("result_keys.json")


def key_paths(doc: Any, prefix: str = "") -> set[str]:
    """Every key path of a JSON document: ``a.b`` for tables, ``a[]`` for lists of tables.

    A list of modes or of samples is a leaf; a list of tables contributes the union of its
    tables' paths, so that the shape, not the count, is pinned. The analyses are the exception:
    each keeps its place (``analyses[0]``), as the model file orders them.
    """
    paths: set[str] = set()
    if isinstance(doc, dict):
        for key, value in doc.items():
            path = f"{prefix}.{key}" if prefix else str(key)
            paths.add(path)
            paths |= key_paths(value, path)
    elif isinstance(doc, list):
        for i, item in enumerate(doc):
            if isinstance(item, dict):
                index = i if prefix == "analyses" else ""
                paths |= key_paths(item, f"{prefix}[{index}]")
    return paths


def result_key_paths(doc: dict[str, Any]) -> set[str]:
    """The contract part of a results.json: without the echo of the settings."""
    return {p for p in key_paths(doc) if ".settings." not in p}


def write_snapshot() -> None:  # pragma: no cover - a maintenance tool
    from aerovib import run
    from aerovib.cli import examples_dir

    snapshot = {
        path.stem: sorted(result_key_paths(run(path).to_dict()))
        for path in sorted(examples_dir().glob("*.toml"))
    }
    SNAPSHOT.write_text(json.dumps(snapshot, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {SNAPSHOT} ({len(snapshot)} examples)")


if __name__ == "__main__":  # pragma: no cover
    sys.path.insert(0, str(Path(__file__).parent))
    write_snapshot()
