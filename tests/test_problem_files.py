"""Every shipped problem file loads, and problems/README.md documents every key of every kind."""

from __future__ import annotations

from pathlib import Path

import pytest

from graspopt.io import load_problem
from graspopt.io.schema import describe, kinds, spec_class

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = sorted((ROOT / "problems").glob("*.toml"))


@pytest.mark.parametrize("path", PROBLEMS, ids=[p.name for p in PROBLEMS])
def test_problem_file_loads(path):
    prob = load_problem(path)
    assert prob.gripper.kind in kinds("gripper")


def test_schema_documented():
    """Regenerate with: graspopt schema --write problems/README.md."""
    text = (ROOT / "problems" / "README.md").read_text()
    missing = []
    for section in ("gripper", "object", "task"):
        for kind in kinds(section):
            if kind.startswith("test-"):
                continue
            if f'`[{section}]` kind = `"{kind}"`' not in text:
                missing.append(f"[{section}] {kind}")
            for row in describe(spec_class(section, kind)):
                if f"`{row['key']}`" not in text:
                    missing.append(f"[{section}] {kind}.{row['key']}")
    assert not missing, "problems/README.md is stale; run graspopt schema --write problems/README.md: " + ", ".join(
        missing
    )


def test_schema_tells_required_keys_from_optional_ones():
    """A key without a default is required; one whose default is "none" (the planner chooses) is optional: the
    sphere's radius must be given, the STU task's vacuum may be omitted."""
    from graspopt.io.schema import describe, spec_class

    rows = {r["key"]: r for r in describe(spec_class("object", "sphere"))}
    assert rows["radius_mm"]["required"] and rows["friction"]["required"]
    task = {r["key"]: r for r in describe(spec_class("task", "half-enveloping"))}
    assert not task["vacuum_kpa"]["required"] and task["vacuum_kpa"]["default"] is None
