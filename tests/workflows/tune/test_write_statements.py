"""What tune's summary says of a start that breaks a constraint and of a privileged design."""

from __future__ import annotations

from robustarm.workflows.tune import write


def test_a_start_that_breaks_a_constraint_is_named_with_by_how_much() -> None:
    report = {"constraints": ["p95 of max_torque <= 1200 N·m", "no plant diverges"],
              "start": {"constraints": [0.017, -1.0]}}  # fmt: skip
    lines = write._start_breaks(report)
    assert len([x for x in lines if x]) == 1
    assert "p95 of max_torque <= 1200 N·m" in lines[0] and "by 1.7 %" in lines[0]
    assert write._start_breaks({"constraints": ["c"], "start": {"constraints": [0.0]}}) == []


def test_a_design_reading_the_plants_acceleration_is_said_to_be_unexportable() -> None:
    robust = '[controller]\ntype = "robust"\nvdot_source = "{}"\n'
    assert write._privileged(robust.format("plant_acceleration"))
    assert not write._privileged(robust.format("difference"))
    assert write._privileged('[controller]\ntype = "robust"\n')  # the default is privileged
    assert not write._privileged('[controller]\ntype = "computed_torque"\n')
    assert "export" in write.PRIVILEGED and "difference" in write.PRIVILEGED
