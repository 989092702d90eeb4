"""The fragile demo step grasps the foods whose published class the system grasps safely, and reports the
planner's refusal (fraction at risk, binding member) for the others."""

from __future__ import annotations

from graspopt.demo import fragile
from graspopt.io.logs import read_log


def test_demo_step(tmp_path):
    res = fragile.run(tmp_path)
    assert res.ok, res.lines
    grasped = [n for n in fragile.OBJECT_FILES if not res.data[n].get("refused")]
    assert grasped, res.lines
    for name in fragile.OBJECT_FILES:
        d = res.data[name]
        if d.get("refused") and d["at_risk_fraction"] is None:  # refused for the hold (sushi at 25 g)
            assert any(name.split("_")[0] in ln and "insufficient_hold" in ln for ln in res.lines)
            continue
        if d.get("refused"):
            assert 0 < d["at_risk_fraction"] <= 1 and "youngs_modulus_kpa" in d["binding_member"]
            assert any("refused before motion" in ln and "binding member" in ln for ln in res.lines)
            continue
        assert not d["fractured"] and 0.8 * d["true_cp_mm"] <= d["stopped_at_mm"] < d["true_fracture_mm"]
        assert (tmp_path / "fragile" / f"{name}.png").stat().st_size > 10_000
        lg = read_log(tmp_path / "fragile" / f"{name}.csv")
        assert [e["name"] for e in lg.meta["events"]] == ["sp", "cp", "done"]
