"""The Python module against the program it shares its library with (docs/python.md).

Run by ctest (python.pytest) with PYTHONPATH at build/python, DISSEL_CLI the dissel program
of the same build and DISSEL_SOURCE_DIR the source tree.
"""
import json
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

import dissel

SOURCE = pathlib.Path(os.environ["DISSEL_SOURCE_DIR"])
CLI = os.environ["DISSEL_CLI"]
KVLCC2 = SOURCE / "data" / "ships" / "kvlcc2-l7.json"


def cli_json(*args):
    out = subprocess.run([CLI, *args, "--json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def without_series(result):
    return {k: v for k, v in result.items() if k != "timeseries"}


S5514 = SOURCE / "data" / "ships" / "5514.json"


def test_hydrostatics_equilibrium_and_gz_are_the_programs_results_to_the_last_digit():
    ship = dissel.load_ship(S5514)
    assert dissel.hydrostatics(ship, heel_deg=10.0, trim_deg=0.5, kg_m=7.0) == cli_json(
        "hydrostatics", str(S5514), "--heel-deg", "10", "--trim-deg", "0.5", "--kg-m", "7")
    eq = dissel.equilibrium(ship)
    assert eq == cli_json("equilibrium", str(S5514))
    assert eq["converged"] is True
    # The free-floating ship displaces its mass (the equilibrium's own particulars).
    assert abs(eq["displacement_t"] - eq["mass_t"]) < 1e-6 * eq["mass_t"]
    gz = dissel.gz(ship, angles_deg=[0.0, 15.0, 30.0], kg_m=7.5)
    assert gz == cli_json("gz", str(S5514), "--angles-deg", "0,15,30", "--kg-m", "7.5")
    assert [p["heel_deg"] for p in gz["points"]] == pytest.approx([0.0, 15.0, 30.0], abs=1e-12)
    assert abs(gz["points"][0]["gz_m"]) < 1e-6 and gz["points"][1]["gz_m"] > 0.0


def test_bad_hydrostatics_arguments_raise_value_error_naming_the_keyword():
    ship = dissel.load_ship(S5514)
    with pytest.raises(ValueError, match="displacement_t"):
        dissel.gz(ship, displacement_t=-1.0)
    with pytest.raises(ValueError, match="heel_deg"):
        dissel.hydrostatics(ship, heel_deg=float("nan"))
    with pytest.raises(ValueError, match="draft_m"):
        dissel.hydrostatics(ship, draft_m=0.0)
    with pytest.raises(ValueError, match="angles_deg"):
        dissel.gz(ship, angles_deg=[])


def test_turning_is_the_programs_result_to_the_last_digit():
    ship = dissel.load_ship(str(KVLCC2))
    py = dissel.turning(ship, rudder_deg=35.0, speed_m_s=1.1725, duration_s=120.0)
    cli = cli_json("turning", str(KVLCC2), "--rudder-deg", "35", "--speed-m-s", "1.1725", "--duration-s", "120")
    assert without_series(py) == cli
    assert py["tactical_diameter_m"] is not None and py["tactical_diameter_m"] > 0.0


def test_zigzag_is_the_programs_result_to_the_last_digit():
    ship = dissel.load_ship(KVLCC2)  # a pathlib.Path works as well as a str
    py = dissel.zigzag(ship, rudder_deg=-20.0, heading_deg=20.0, speed_m_s=1.1725, duration_s=120.0,
                       integrator="rk4", time_step_s=0.05)
    cli = cli_json("zigzag", str(KVLCC2), "--rudder-deg", "-20", "--heading-deg", "20", "--speed-m-s", "1.1725",
                   "--duration-s", "120", "--integrator", "rk4", "--time-step-s", "0.05")
    assert without_series(py) == cli
    assert py["first_overshoot_deg"] > 0.0


def test_simulate_is_the_programs_result_to_the_last_digit(tmp_path):
    ship = dissel.load_ship(KVLCC2)
    times, angles = [0.0, 5.0, 7.0, 30.0, 32.0, 60.0], [0.0, 0.0, 20.0, 20.0, -10.0, -10.0]
    py = dissel.simulate(ship, rudder_time_s=times, rudder_deg=angles, speed_m_s=1.1725)
    csv = tmp_path / "rudder.csv"
    csv.write_text("time_s,rudder_deg\n" + "".join(f"{t!r},{a!r}\n" for t, a in zip(times, angles)))
    cli = cli_json("simulate", str(KVLCC2), "--rudder-csv", str(csv), "--speed-m-s", "1.1725",
                   "--out", str(tmp_path / "out"))
    files = ("ship_file", "case_file", "rudder", "timeseries_csv")
    assert without_series(py) == {k: v for k, v in cli.items() if k not in files}
    assert py["duration_s"] == 60.0 and py["timeseries"]["time_s"][-1] == 60.0
    # The rudder follows the orders: at 20 deg by 30 s, on its way to -10 deg after 32 s.
    ts = py["timeseries"]
    assert abs(ts["rudder_deg"][np.searchsorted(ts["time_s"], 30.0)] - 20.0) < 1e-6
    assert py["final"]["rudder_deg"] == pytest.approx(-10.0, abs=1e-6)


def test_a_bad_rudder_history_names_the_point():
    ship = dissel.load_ship(KVLCC2)
    with pytest.raises(ValueError, match=r"rudder_time_s\[2\]"):
        dissel.simulate(ship, rudder_time_s=[0.0, 5.0, 5.0], rudder_deg=[0.0, 10.0, 10.0], speed_m_s=1.0)
    with pytest.raises(ValueError, match="rudder_deg"):
        dissel.simulate(ship, rudder_time_s=[0.0, 5.0], rudder_deg=[0.0], speed_m_s=1.0)
    with pytest.raises(ValueError, match=r"rudder_deg\[1\]"):
        dissel.simulate(ship, rudder_time_s=[0.0, 5.0], rudder_deg=[0.0, 80.0], speed_m_s=1.0)


def test_the_tolerance_is_the_programs_flag():
    ship = dissel.load_ship(KVLCC2)
    py = dissel.zigzag(ship, rudder_deg=10.0, heading_deg=10.0, speed_m_s=1.1725, duration_s=80.0, tolerance=1e-5)
    cli = cli_json("zigzag", str(KVLCC2), "--rudder-deg", "10", "--heading-deg", "10", "--speed-m-s", "1.1725",
                   "--duration-s", "80", "--tolerance", "1e-5")
    assert without_series(py) == cli
    with pytest.raises(ValueError, match="tolerance"):
        dissel.turning(ship, rudder_deg=35.0, speed_m_s=1.1725, integrator="rk4", tolerance=1e-6)
    with pytest.raises(ValueError, match="tolerance"):
        dissel.turning(ship, rudder_deg=35.0, speed_m_s=1.1725, tolerance=0.0)


def test_a_ship_dict_gives_the_same_ship_as_its_file():
    with open(KVLCC2) as f:
        d = json.load(f)
    from_dict = dissel.load_ship(d, base_dir=str(KVLCC2.parent))
    from_file = dissel.load_ship(str(KVLCC2))
    assert from_dict.name == from_file.name and from_dict.mass_kg == from_file.mass_kg
    a = dissel.turning(from_dict, rudder_deg=20.0, speed_kn=4.0, duration_s=60.0)
    b = dissel.turning(from_file, rudder_deg=20.0, speed_kn=4.0, duration_s=60.0)
    assert without_series(a) == without_series(b)
    # And the ship's own dict reads back as the same ship.
    again = dissel.load_ship(from_file.to_dict(), base_dir=str(KVLCC2.parent))
    assert again.mass_kg == from_file.mass_kg


def test_the_time_series_are_numpy_arrays_of_the_run():
    r = dissel.turning(dissel.load_ship(str(KVLCC2)), rudder_deg=35.0, speed_m_s=1.1725, duration_s=120.0,
                       output_interval_s=0.5)
    ts = r["timeseries"]
    t = ts["time_s"]
    assert isinstance(t, np.ndarray) and t.dtype == np.float64
    # Every output interval, from the start of the approach to the end of the run (the
    # turn's duration counts from the execute).
    assert np.max(np.abs(np.diff(t) - 0.5)) < 1e-9 and t[0] == 0.0 and t[-1] >= 120.0
    for key in ("x_m", "y_m", "heading_deg", "drift_deg", "roll_deg", "u_m_s", "v_m_s", "yaw_rate_deg_s", "rudder_deg"):
        assert ts[key].shape == t.shape, key
    # A 35 deg starboard turn: the rudder reaches +35 deg and the heading turns past 180 deg
    # (to starboard: negative, heading positive to port, docs/frames.md).
    assert abs(ts["rudder_deg"].max() - 35.0) < 1e-9
    assert ts["heading_deg"][-1] < -180.0
    assert r["time_to_180_s"] < 120.0


def test_a_bad_ship_dict_raises_value_error_naming_the_field():
    with open(KVLCC2) as f:
        d = json.load(f)
    d["mass"]["mass_kg"] = -1.0
    with pytest.raises(ValueError, match=r"ship dict.*/mass/mass_kg"):
        dissel.load_ship(d, base_dir=str(KVLCC2.parent))
    with pytest.raises(ValueError, match=r"load_ship\(source\)"):
        dissel.load_ship(42)


def test_a_missing_file_raises_value_error_naming_it():
    with pytest.raises(ValueError, match="no-such-ship.json"):
        dissel.load_ship("no-such-ship.json")


def test_bad_arguments_raise_value_error_with_the_programs_words():
    ship = dissel.load_ship(str(KVLCC2))
    with pytest.raises(ValueError, match=r"rudder_deg.*within the rudder's stop"):
        dissel.turning(ship, rudder_deg=1000.0, speed_m_s=1.0)
    with pytest.raises(ValueError, match=r"rudder_deg"):
        dissel.turning(ship, rudder_deg=float("nan"), speed_m_s=1.0)
    with pytest.raises(ValueError, match=r"speed_m_s, speed_kn.*exactly one"):
        dissel.turning(ship, rudder_deg=10.0, speed_m_s=1.0, speed_kn=2.0)
    with pytest.raises(ValueError, match=r"speed_m_s.*positive"):
        dissel.turning(ship, rudder_deg=10.0, speed_m_s=float("inf"))
    with pytest.raises(ValueError, match=r"duration_s"):
        dissel.zigzag(ship, rudder_deg=10.0, heading_deg=10.0, speed_m_s=1.0, duration_s=1e9)
    with pytest.raises(ValueError, match=r"heading_deg.*non-zero"):
        dissel.zigzag(ship, rudder_deg=10.0, heading_deg=0.0, speed_m_s=1.0)
    with pytest.raises(ValueError, match=r"integrator"):
        dissel.turning(ship, rudder_deg=10.0, speed_m_s=1.0, integrator="euler")
    # The program refuses the same rudder order with the same words.
    out = subprocess.run([CLI, "turning", str(KVLCC2), "--rudder-deg", "1000", "--speed-m-s", "1"],
                         capture_output=True, text=True)
    assert out.returncode == 2 and "within the rudder's stop" in out.stderr


def test_captive_forces_mirror_with_the_hull():
    # The 5514's hull, rudders and propellers are mirror-symmetric about y = 0: the condition
    # mirrored (drift, rudder, heel and yaw rate negated) gives X, Z and M unchanged and Y, K
    # and N negated, part by part.
    ship = dissel.load_ship(S5514)
    a = dissel.captive(ship, speed_kn=18.0, drift_deg=8.0, rudder_deg=10.0, heel_deg=5.0, yaw_rate_deg_s=0.4)
    b = dissel.captive(ship, speed_kn=18.0, drift_deg=-8.0, rudder_deg=-10.0, heel_deg=-5.0, yaw_rate_deg_s=-0.4)
    assert a["propeller_rps"] == b["propeller_rps"] > 0.0
    for part in (a, b, a["hull"], a["rudders"]):
        assert abs(part["force_n"][1]) > 1e3  # a side force worth mirroring
    for pa, pb in ((a, b), (a["hull"], b["hull"]), (a["rudders"], b["rudders"]), (a["propellers"], b["propellers"])):
        scale = max(abs(v) for v in pa["force_n"])
        lever = scale * ship.length_pp_m
        fa, fb, ma, mb = pa["force_n"], pb["force_n"], pa["moment_nm"], pb["moment_nm"]
        assert fa[0] == pytest.approx(fb[0], abs=1e-6 * scale)
        assert fa[1] == pytest.approx(-fb[1], abs=1e-6 * scale)
        assert fa[2] == pytest.approx(fb[2], abs=1e-6 * scale)
        assert ma[0] == pytest.approx(-mb[0], abs=1e-6 * lever)
        assert ma[1] == pytest.approx(mb[1], abs=1e-6 * lever)
        assert ma[2] == pytest.approx(-mb[2], abs=1e-6 * lever)


def test_captive_straight_ahead_at_self_propulsion_has_no_net_surge():
    # The default propeller rate is the self-propulsion rate at the speed: thrust balances the
    # resistance, so the net surge force vanishes while the hull's does not.
    ship = dissel.load_ship(S5514)
    r = dissel.captive(ship, speed_kn=18.0)
    resistance = -r["hull"]["force_n"][0] - r["rudders"]["force_n"][0]
    assert resistance > 1e5  # newtons: a 9000 t ship at 18 kn
    assert abs(r["force_n"][0]) < 1e-6 * resistance
    assert r["propellers"]["force_n"][0] == pytest.approx(resistance, rel=1e-6)
    for k in (1,):
        assert abs(r["force_n"][k]) < 1e-6 * resistance
    for k in (0, 2):
        assert abs(r["moment_nm"][k]) < 1e-6 * resistance * ship.length_pp_m
    # With the propeller stopped, the hull's resistance is all that is left of the surge.
    stopped = dissel.captive(ship, speed_kn=18.0, propeller_rps=0.0)
    assert stopped["propeller_rps"] == 0.0
    assert stopped["force_n"][0] < -0.5 * resistance


def test_captive_is_the_programs_row_in_its_file_conventions(tmp_path):
    # `dissel captive` prints the 5514 data's conventions (docs/captive.md): kN and kN m, beta
    # positive moving to starboard (dissel's drift negated), roll = -M_x. The module gives
    # dissel's frame in SI; the two are the same numbers once converted.
    cases = tmp_path / "cases.csv"
    cases.write_text("run,beta_deg,delta_deg,heel_deg,speed_kn\nA,-6,15,0,18\n")
    row = cli_json("captive", str(S5514), "--cases", str(cases))["runs"][0]
    ship = dissel.load_ship(S5514)
    r = dissel.captive(ship, speed_kn=18.0, drift_deg=6.0, rudder_deg=15.0)
    assert r["force_n"][0] / 1e3 == pytest.approx(row["surge_kN"], rel=1e-12)
    assert r["force_n"][1] / 1e3 == pytest.approx(row["sway_kN"], rel=1e-12)
    assert r["moment_nm"][2] / 1e3 == pytest.approx(row["yaw_kNm"], rel=1e-12)
    assert -r["moment_nm"][0] / 1e3 == pytest.approx(row["roll_kNm"], rel=1e-12)


def test_bad_captive_arguments_raise_value_error_naming_the_keyword():
    ship = dissel.load_ship(str(KVLCC2))
    with pytest.raises(ValueError, match=r"drift_deg.*within \+-90"):
        dissel.captive(ship, speed_m_s=1.0, drift_deg=95.0)
    with pytest.raises(ValueError, match=r"heel_deg"):
        dissel.captive(ship, speed_m_s=1.0, heel_deg=float("nan"))
    with pytest.raises(ValueError, match=r"rudder_deg.*within the rudder's stop"):
        dissel.captive(ship, speed_m_s=1.0, rudder_deg=1000.0)
    with pytest.raises(ValueError, match=r"speed_m_s, speed_kn.*exactly one"):
        dissel.captive(ship)
    with pytest.raises(ValueError, match=r"yaw_rate_deg_s"):
        dissel.captive(ship, speed_m_s=1.0, yaw_rate_deg_s=float("inf"))
    with pytest.raises(ValueError, match=r"propeller_rps"):
        dissel.captive(ship, speed_m_s=1.0, propeller_rps=-1.0)


def test_the_examples_of_docs_python_md_run():
    text = (SOURCE / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has no python example"
    cwd = os.getcwd()
    os.chdir(SOURCE)  # the examples use the repository's paths
    try:
        for code in blocks:
            exec(compile(code, "docs/python.md", "exec"), {})
    finally:
        os.chdir(cwd)


def kvlcc2_step_track():
    """The KVLCC2 under a 10 deg step at 6-10 s, its track every 1 s for 60 s (no noise)."""
    ship = dissel.load_ship(KVLCC2)
    run = dissel.simulate(ship, rudder_time_s=[0.0, 6.0, 10.0, 60.0], rudder_deg=[0.0, 0.0, 10.0, 10.0],
                          speed_m_s=1.1725, output_interval_s=1.0)
    ts = run["timeseries"]
    return ship, {"time_s": ts["time_s"], "x_m": ts["x_m"], "y_m": ts["y_m"]}


def test_invert_is_the_programs_result_to_the_last_digit(tmp_path):
    ship, track = kvlcc2_step_track()
    py = dissel.invert(ship, track=track, speed_m_s=1.1725, noise_m=0.01, threads=1)
    csv = tmp_path / "track.csv"
    csv.write_text("time_s,x_m,y_m\n" + "".join(f"{t!r},{x!r},{y!r}\n" for t, x, y in
                                                zip(track["time_s"], track["x_m"], track["y_m"])))
    out = tmp_path / "inv"
    cli = json.loads(subprocess.run([CLI, "invert", str(KVLCC2), "--track", str(csv), "--speed-m-s", "1.1725",
                                     "--noise-m", "0.01", "--threads", "1", "--out", str(out), "--json"],
                                    capture_output=True, text=True, check=True).stdout)
    files = ("ship_file", "track_file", "files")
    # The posterior sigma comes from a dense factorisation whose last bits follow the memory
    # layout of the process (measured: 2.9002142239976534, ...78066 and ...7793 deg in three
    # processes); it is compared to 1e-12, everything else to the last digit.
    sigma = "max_rudder_sigma_deg"
    assert py[sigma] == pytest.approx(cli[sigma], rel=1e-12)
    assert {k: v for k, v in py.items() if k not in ("rudder", "track", sigma)} == \
        {k: v for k, v in cli.items() if k not in files + (sigma,)}
    # The arrays are rudder.csv's columns (written to 9 significant digits).
    rows = np.loadtxt(out / "rudder.csv", delimiter=",", comments="#", skiprows=2)
    np.testing.assert_allclose(py["rudder"]["time_s"], rows[:, 0], rtol=1e-8)
    np.testing.assert_allclose(py["rudder"]["rudder_deg"], rows[:, 1], rtol=1e-8, atol=1e-9)
    # The round trip: the step's 10 deg is found once it is held (the smooth prior spreads the
    # step itself over the knots about it).
    t, a = py["rudder"]["time_s"], py["rudder"]["rudder_deg"]
    assert np.all(np.abs(a[t >= 20] - 10.0) < 0.5), a
    assert py["status"] == "ok" and py["track"]["x_m"].shape == track["x_m"].shape


def test_bad_invert_arguments_raise_value_error_naming_them():
    ship, track = kvlcc2_step_track()
    with pytest.raises(ValueError, match=r'track\["heading"\]'):
        dissel.invert(ship, track=dict(track, heading=track["x_m"]), speed_m_s=1.1725)
    with pytest.raises(ValueError, match=r"fix 3, column time_s"):
        t = track["time_s"].copy()
        t[3] = t[2]
        dissel.invert(ship, track=dict(track, time_s=t), speed_m_s=1.1725)
    with pytest.raises(ValueError, match="stall_chi2"):
        dissel.invert(ship, track=track, speed_m_s=1.1725, stall_chi2=-1.0)
    with pytest.raises(ValueError, match="rudder_prior"):
        dissel.invert(ship, track=track, speed_m_s=1.1725, rudder_prior="smoothest")
    with pytest.raises(ValueError, match="initial_rudder_deg"):
        dissel.invert(ship, track=track, speed_m_s=1.1725, initial_rudder_deg=40.0)


CAMPAIGN = SOURCE / "calibration" / "kvlcc2.json"
SHARED_TURNING = SOURCE.parent / "shared" / "data" / "kvlcc2" / "free_running_turning.csv"


@pytest.mark.skipif(not SHARED_TURNING.exists(), reason="../shared/data is absent")
def test_calibrate_is_the_programs_summary(tmp_path):
    py = dissel.calibrate(CAMPAIGN)
    subprocess.run([CLI, "calibrate", str(CAMPAIGN), "--out", str(tmp_path), "--no-checkpoint"],
                   capture_output=True, text=True, check=True)
    cli = json.loads((tmp_path / "summary.json").read_text())
    timing = ("wall_time_s",)

    def comparable(d):
        return {k: (comparable(v) if isinstance(v, dict) else v) for k, v in d.items() if k not in timing}
    assert comparable({k: v for k, v in py.items() if k != "calibrated_ship"}) == comparable(cli)
    # The calibrated ship is the file the program writes, and it turns as the summary says.
    ship = py["calibrated_ship"]
    written = dissel.load_ship(tmp_path / "ship-calibrated.json")
    assert ship.to_dict()["forces"] == written.to_dict()["forces"]
    turn = dissel.turning(ship, rudder_deg=-35, speed_m_s=1.1725, duration_s=120, integrator="rk4")
    assert turn["advance_lpp"] == pytest.approx(3.11, abs=0.15)


def test_a_bad_campaign_dict_raises_value_error_naming_the_field():
    campaign = json.loads(CAMPAIGN.read_text())
    campaign["constants"][0]["lower"] = "one"
    with pytest.raises(ValueError, match=r"/constants/0/lower"):
        dissel.calibrate(campaign, base_dir=str(CAMPAIGN.parent))


def report_campaign(folder):
    """A short report campaign on the MMG KVLCC2 (fast): a turn, a zigzag and a synthetic inverse."""
    campaign = {
        "name": "python report test",
        "ship": str(KVLCC2),
        "settings": {"time_step_s": 0.1, "output_interval_s": 1.0},
        "turning": [{"name": "port 35", "rudder_deg": -35, "speed_m_s": 1.1725, "duration_s": 60,
                     "measured": {"advance_m": 21.8}}],
        "zigzag": [{"name": "10/10", "rudder_deg": 10, "check_deg": 10, "speed_m_s": 1.1725, "duration_s": 40}],
        "inverse": [{"name": "synthetic turn", "method": "quasi-steady", "speed_m_s": 1.1725,
                     "synthetic": {"manoeuvre": "turning", "rudder_deg": 20, "duration_s": 20,
                                   "fix_interval_s": 1.0, "noise_m": 0.01, "seed": 2}}],
    }
    path = folder / "campaign.json"
    path.write_text(json.dumps(campaign, indent=1))
    return path


def test_report_is_the_programs_report(tmp_path):
    campaign = report_campaign(tmp_path)
    py = dissel.report(campaign, tmp_path / "py")
    subprocess.run([CLI, "report", str(campaign), "--out", str(tmp_path / "cli")],
                   capture_output=True, text=True, check=True)
    cli = json.loads((tmp_path / "cli" / "report.json").read_text())
    # The returned dict is the folder's report.json ...
    assert py == json.loads((tmp_path / "py" / "report.json").read_text())
    assert (tmp_path / "py" / "report.html").is_file()
    assert sorted(p.name for p in (tmp_path / "py" / "plots").iterdir()) == \
        sorted(p.name for p in (tmp_path / "cli" / "plots").iterdir())

    # ... and the program's, but for the run times and the command line.
    def comparable(d):
        if isinstance(d, dict):
            return {k: comparable(v) for k, v in d.items() if k not in ("seconds", "reproducibility")}
        if isinstance(d, list):
            return [comparable(v) for v in d]
        return d
    assert comparable(py) == comparable(cli)
    assert py["reproducibility"]["command_line"].startswith("python: dissel.report(")
    assert py["reproducibility"]["inputs"] == cli["reproducibility"]["inputs"]
    # The turn is the MMG KVLCC2's: its advance within 0.15 L of the 3.11 L measured (SIMMAN
    # 2008, as test_calibrate_...), and the campaign's 21.8 m compared with it.
    turn = next(m for m in py["manoeuvres"] if m["id"] == "turning-port-35")
    assert turn["status"] == "completed"
    assert turn["measures"]["advance_lpp"] == pytest.approx(3.11, abs=0.15)
    assert turn["comparison"]["advance_m"]["measured"] == 21.8


def test_a_bad_report_campaign_raises_value_error_naming_the_key(tmp_path):
    campaign = report_campaign(tmp_path)
    j = json.loads(campaign.read_text())
    j["zigzag"][0]["check_deg"] = "ten"
    campaign.write_text(json.dumps(j))
    with pytest.raises(ValueError, match=r"/zigzag/0/check_deg"):
        dissel.report(campaign, tmp_path / "out")
    assert not (tmp_path / "out").exists()
    with pytest.raises(ValueError, match=r"report\(out_dir\)"):
        dissel.report(report_campaign(tmp_path), 3)
