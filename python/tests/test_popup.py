"""The Python package against the CLI (same functions, same bytes) and against closed forms."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import popup


def test_plan_is_the_cli_plan_byte_for_byte(cli, tmp_path):
    """popup.plan and `popup plan` write the same plan.json for the same folder (lab A,
    flexible check included), and the arrays are its samples."""
    out = tmp_path / "lab_a"
    cli("plan", "scenes/lab_target_a.toml", "-o", out)
    cli_text = (out / "plan.json").read_text()
    p = popup.plan("scenes/lab_target_a.toml", output=out)
    assert p.text == cli_text
    data = json.loads(cli_text)
    assert p.duration == data["duration"]
    assert p.status == "optimal"
    assert len(p.t) == len(data["samples"])
    assert p.q.shape == (len(data["samples"]), len(data["joint_names"]))
    assert np.array_equal(p.q[-1], np.array(data["samples"][-1]["q"]))
    assert p.moment_ratios.shape == (len(p.t), len(data["sections"]))
    assert p.max_moment_ratio == pytest.approx(p.moment_ratios.max(), rel=1e-12)
    assert p.margins["flexible"]["verdict"] == "pass"
    assert (out / "plan.json").read_text() == cli_text


def test_debris_capture_matches_the_cli(cli, tmp_path):
    """The README's scene, flexible check included: popup.plan returns the CLI's
    duration and samples (the same plan.json bytes)."""
    # The CLI runs beside the library call (two processes: a plan's flexible check
    # is ~7 s); the plan file does not depend on the output folder.
    cli_out, out = tmp_path / "cli", tmp_path / "py"
    proc = cli.start("plan", "scenes/debris_capture.toml", "-o", cli_out)
    p = popup.plan("scenes/debris_capture.toml", output=out)
    cli.finish(proc)
    cli_text = (cli_out / "plan.json").read_text()
    assert p.text == cli_text
    assert (out / "plan.json").read_text() == cli_text
    data = json.loads(cli_text)
    assert p.duration == data["duration"]
    assert np.array_equal(p.t, np.array([s["t"] for s in data["samples"]]))
    assert np.array_equal(p.qd, np.array([s["qd"] for s in data["samples"]]))


def test_verify_reproduces_the_flexible_check(tmp_path):
    """The plan's own flexible check is popup verify's default replay: the same verdict and
    the same largest moment ratio, bit for bit (the replay is deterministic)."""
    p = popup.plan("scenes/lab_target_a.toml", output=tmp_path / "a")
    r = popup.verify(p)
    assert r.verdict == "pass" and r.passed
    assert r.max_moment_ratio == p.margins["flexible"]["max_moment_ratio"]
    # The same file from disk, with a defect set.
    reports = popup.verify(tmp_path / "a" / "plan.json", ["scenes/defects/misalign_j3_4deg.toml"])
    assert len(reports) == 1 and reports[0].data["defect_files"] == ["scenes/defects/misalign_j3_4deg.toml"]


def test_retime_trapezoid_closed_form(tmp_path, cli):
    """A straight joint path of length D under vmax, amax: the time-optimal duration is
    D/vmax + vmax/amax (velocity reached), and the CLI says the same."""
    csv = tmp_path / "line.csv"
    csv.write_text("joint1,joint2\n0.0,0.0\n1.0,0.5\n")
    r = popup.retime(csv, vmax=[0.2, 0.2], amax=0.1, solver="ra", grid=2000)
    d, v, a = 1.0, 0.2, 0.1
    assert r.status == "optimal"
    assert r.duration == pytest.approx(d / v + v / a, rel=2e-3)
    assert r.qd[:, 0].max() == pytest.approx(v, rel=1e-3)
    assert abs(r.qdd[:, 0]).max() <= a * (1 + 1e-3)
    cli_json = json.loads(cli("retime", csv, "--vmax", "0.2", "--amax", "0.1", "--solver", "ra",
                              "--grid", "2000", "--json").stdout)
    assert r.duration == cli_json["duration"]


def test_retime_robot_plan_file_verifies(tmp_path):
    """With a robot and an output, retime writes a plan file that verify reads (the
    lab prototype's path, no flexible check)."""
    out = tmp_path / "proto.json"
    r = popup.retime("scenes/paths/prototype_q0_to_a.csv", robot="urdf/popup_prototype.urdf",
                     gravity=(0, 0, -9.81), output=out, flex_check=False)
    assert out.is_file() and r.plan is not None
    assert r.plan.duration == r.duration
    assert r.max_moment_ratio is not None and r.max_moment_ratio <= 1.0 + 1e-6


def test_size_closed_forms():
    """Stein's M_c = π p r³ and Wielgosz's M_c = (π/4) π p r³ (Eqs. 2.4, 2.5), M_w = M_c / 2
    (Eq. 2.3), the allowed tip force M_w / (SF L), and the pressure for a tip load inverts it."""
    r, t, length, p, sf = 0.05, 1e-4, 0.5, 30e3, 2.0
    s = popup.size(r, t, length, p, safety_factor=sf, tip_load=1.0)
    assert s["stein"]["collapse_moment"] == pytest.approx(math.pi * p * r**3, rel=1e-12)
    mw = math.pi**2 / 8 * p * r**3
    assert s["wielgosz"]["collapse_moment"] == pytest.approx(2 * mw, rel=1e-12)
    assert s["wielgosz"]["wrinkling_moment"] == pytest.approx(mw, rel=1e-12)
    assert s["allowed_tip_force"] == pytest.approx(mw / sf / length, rel=1e-12)
    need = s["tip_load"]["pressure_needed"]
    assert math.pi**2 / 8 * need * r**3 / sf == pytest.approx(1.0 * length, rel=1e-6)


def test_errors_are_exceptions_with_popups_message(tmp_path):
    with pytest.raises(popup.InputError, match="no_such_scene.toml"):
        popup.plan(tmp_path / "no_such_scene.toml")
    csv = tmp_path / "line.csv"
    csv.write_text("0.0\n1.0\n")
    with pytest.raises(popup.InputError, match="vmax"):
        popup.retime(csv, amax=1.0)
    with pytest.raises(popup.InputError, match="formulation"):
        popup.size(0.05, 1e-4, 0.5, 3e4, formulation="nope")
    # 1 Pa cannot carry the prototype's own weight: infeasible, with the pressure it needs.
    with pytest.raises(popup.InfeasibleError, match="(?i)pressure"):
        popup.retime("scenes/paths/prototype_q0_to_a.csv", robot="urdf/popup_prototype.urdf",
                     gravity=(0, 0, -9.81), pressure=1.0)
    assert issubclass(popup.InfeasibleError, popup.PopupError)


def test_campaign_small_and_deterministic(tmp_path):
    """Two samples of lab A's spec at the screening fidelity: the summary counts them,
    and the same seed gives the same records."""
    kw = dict(settings="scenes/campaigns/verify_fast.toml", output=tmp_path / "c")
    a = popup.campaign("scenes/lab_target_a.toml", samples=2, seed=3, **kw)
    assert a.evaluated == 2 and a.passed + a.failed + a.data["errors"] == 2
    lo, hi = a.pass_rate_ci95
    assert 0.0 <= lo <= a.pass_rate <= hi <= 1.0
    b = popup.campaign("scenes/lab_target_a.toml", samples=2, seed=3, **kw)
    assert a.data == b.data
    assert not (tmp_path / "c").exists(), "popup.campaign writes nothing"
