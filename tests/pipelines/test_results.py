"""The one case result and its checks: a verdict computed once, read alike by the command line,
the HTML report and the tests."""

import json
import math

import pytest

from pipelines.results import CaseResult, Check


def test_a_check_computes_its_verdict_from_its_criterion():
    assert Check.below("d", 0.04, 0.06, unit="%").verdict == "pass"
    assert Check.below("d", 0.06, 0.06, unit="%").verdict == "fail"  # the bound itself is not below it
    assert Check.above("margin", 1e-4, 0.0).passed and not Check.above("margin", -1e-4, 0.0).passed
    assert Check.within("Kv", 3.2, 3.0, 3.5).passed and not Check.within("Kv", 2.9, 3.0, 3.5).passed
    c = Check.below("CL against the data", 0.0455, 0.06, unit="%", source="the paper's claim")
    assert c.measured_text == "4.55%" and c.tolerance_text == "< 6% (the paper's claim)"
    with pytest.raises(ValueError, match="NaN"):
        Check.below("broken", math.nan, 0.1)
    with pytest.raises(ValueError, match="verdict"):
        Check("x", 1.0, "below", 2.0, "maybe")
    d = c.as_dict()
    assert Check.from_dict(json.loads(json.dumps(d))).as_dict() == d


def test_a_case_result_has_the_status_and_message_of_its_checks():
    ok, bad = Check.below("a", 0.1, 1.0), Check.below("b", 2.0, 1.0)
    r = CaseResult({"rows": [1, 2]}, [ok, bad])
    assert r.rows == r["rows"] == [1, 2] and r.status == 1 and r.failed == [bad]
    assert r.message == "1 of 2 checks fail: b"
    assert CaseResult({}, [ok]).status == 0 and CaseResult({}, []).message == "no checks"
    with pytest.raises(TypeError):
        CaseResult({}, [{"name": "not a Check"}])
    with pytest.raises(AttributeError):
        r.absent


@pytest.mark.parametrize("case, stage", [("ground-drag", "ground-drag"), ("damping", "damping")])
def test_one_verdict_per_check_in_the_cli_the_report_and_the_case(case, stage, wig, tmp_path):
    """The validation's checks as `wig validate CASE --json` prints them, as the HTML report's
    summary lists them (the default preset: the same lattice as the command) and as the case
    result holds them: equal, verdicts included."""
    from pipelines.reports.html import PRESETS, build_report
    from pipelines.validation.damping import rotary_damping
    from pipelines.validation.ground_drag import ground_induced_drag

    cli = wig("validate", case, "--json").json()["checks"]
    report = [{k: v for k, v in c.items() if k != "section"} for c in
              build_report(tmp_path, "default", stages=[stage])["summary"]]
    run = {"ground-drag": lambda: ground_induced_drag(**PRESETS["default"]["ground_drag"]),
           "damping": lambda: rotary_damping(**PRESETS["default"]["damping"])}[case]
    direct = json.loads(json.dumps([c.as_dict() for c in run().checks]))
    assert cli == report == direct and len(direct) >= 1
    assert all(c["passed"] for c in direct), [c["name"] for c in direct if not c["passed"]]
