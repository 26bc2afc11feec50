"""Notebook 10's table of classes: one row per registered class, with a one-line rule."""

from dhlab.ik.classify import registry, rules


def test_every_registered_class_has_a_one_line_rule_its_joints_and_what_it_controls():
    rows = rules()
    assert [r["class"] for r in rows] == [g.NAME for g in registry()]
    for r, g in zip(rows, registry()):
        assert r["rule"] and "\n" not in r["rule"] and not r["rule"].startswith(g.NAME + ":"), r
        assert "; controls" not in r["rule"] and len(r["rule"]) < 120, r
        assert r["joints"].split(" or ") == list(g.TYPES)
        assert r["controls"] == str(getattr(g.CONTROLS, "value", g.CONTROLS)) and r["controls"]
    elbow = next(r for r in rows if r["class"] == "elbow-3R")
    assert "perpendicular" in elbow["rule"] and "parallel" in elbow["rule"]
