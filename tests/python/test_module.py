"""The Python module: configs with the command line's own messages,
runs that write the command line's folders, an engine stepped from Python, and the
threshold study. Run by ctest (tests/CMakeLists.txt) with build/python on PYTHONPATH and
SEDONSET_BINARY naming the command line built next to it."""
import json
import os
import subprocess

import numpy as np
import pytest

import sedonset

BINARY = os.environ["SEDONSET_BINARY"]

TINY = """[system]
dim = 2
n = 24
fill_height = 3.0
[contact]
restitution = 0.5
[fluid]
theta = 0.3
re_star = 10.0
drag = "linear"
[run]
t_max = 5.0
"""


def cli(*args, cwd=None):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, cwd=cwd)


def test_a_config_reads_presets_overrides_and_resolves():
    c = sedonset.Config("S-1-quick", {"fluid.theta": 0.3, "system.n": 100})
    assert c["fluid.theta"] == 0.3
    assert c["system.n"] == 100
    assert c["fluid.drag"] == "quadratic"
    c.set("contact.restitution", 0.5)
    assert c["contact.restitution"] == 0.5
    assert "restitution = 0.5" in c.resolved()
    assert c.values()["system.dim"] == 3


def test_the_extensions_keys_and_presets_reach_python():
    # MODEL.md §3 and §12: the switches beyond the study, from a preset and as overrides.
    c = sedonset.Config("S-1-quick-every-effect")
    assert c["fluid.profile"] == "wall"
    assert c["fluid.turbulence"] == "field"
    assert c["contact.restitution_model"] == "stokes"
    d = sedonset.Config("S-1-quick", {"fluid.turbulence": "stress", "fluid.turbulence_intensity": 0.2})
    assert 'turbulence = "stress"' in d.resolved()
    assert "turbulence_time_t0" in d.resolved()
    assert "turbulence" not in sedonset.Config("S-1-quick").resolved()


def test_bad_input_raises_the_command_lines_own_message(tmp_path):
    bad = sedonset.Config("S-1-quick", {"fluid.theta": -1})
    with pytest.raises(sedonset.ConfigError) as err:
        bad.validate()
    shown = cli("run", "S-1-quick", "--set", "fluid.theta=-1", "--out", str(tmp_path / "x"))
    assert shown.returncode == 2
    assert str(err.value) in shown.stderr
    assert "fluid.theta = -1: must be in (0, 100]" in str(err.value)
    with pytest.raises(sedonset.ConfigError, match="no such file"):
        sedonset.Config(str(tmp_path / "missing.toml"))
    with pytest.raises(KeyError):
        sedonset.Config("S-1-quick")["fluid.no_such_key"]
    assert issubclass(sedonset.ConfigError, ValueError)


def test_a_run_from_python_writes_the_command_lines_folder(tmp_path):
    (tmp_path / "tiny.toml").write_text(TINY)
    r = sedonset.run(sedonset.Config(str(tmp_path / "tiny.toml")), out=str(tmp_path / "py"), threads=2)
    assert cli("run", str(tmp_path / "tiny.toml"), "--out", str(tmp_path / "cli"), "--quiet").returncode == 0
    for f in ("timeseries.csv", "profiles.csv", "final.xyz", "config.toml"):
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert r["exit_code"] == 0
    assert r["summary"]["state_hash"] == cli_summary["state_hash"]
    ts = r["timeseries"]
    assert isinstance(ts["t"], np.ndarray) and ts["t"].dtype == np.float64
    assert ts["t"][0] == 0.0 and ts["t"][-1] == pytest.approx(r["summary"]["t_end"], rel=1e-9)
    assert len(ts["q_star"]) == len(ts["t"])
    assert r["profiles"]["phi"].max() <= 1.0


def test_an_engine_stepped_from_python_is_the_runs_engine(tmp_path):
    (tmp_path / "tiny.toml").write_text(TINY)
    cfg = sedonset.Config(str(tmp_path / "tiny.toml"))
    r = sedonset.run(cfg, out=str(tmp_path / "run"))
    e = sedonset.Engine(cfg)
    assert len(e) == 24 and e.dim == 2 and e.steps == 0
    e.step(r["summary"]["steps"])
    assert e.time == pytest.approx(r["summary"]["t_end"], rel=1e-12)
    # final.xyz rows are by id with 10 significant digits: the engine's state, rounded.
    rows = (tmp_path / "run" / "final.xyz").read_text().splitlines()[2:]
    xz = np.array([[float(w) for w in (row.split()[1], row.split()[3])] for row in rows])
    np.testing.assert_allclose(e.positions(), xz, rtol=1e-9, atol=1e-9)
    vxz = np.array([[float(w) for w in (row.split()[4], row.split()[6])] for row in rows])
    np.testing.assert_allclose(e.velocities(), vxz, rtol=1e-9, atol=1e-9)
    phi = np.array([float(row.split()[-2]) for row in rows])
    np.testing.assert_allclose(e.phi(), phi, rtol=1e-9, atol=1e-9)
    assert e.positions().shape == (24, 2) and e.diameters().shape == (24,)
    assert e.kinetic_energy() > 0.0


def test_the_threshold_study_from_python_is_the_command_lines(tmp_path):
    cfg_text = TINY.replace("theta = 0.3\n", "theta = 0.1\n").replace("t_max = 5.0", "t_max = 40.0") + (
        "[study]\nmembers = 3\ntol = 0.3\ntheta_lo = 0.06\ntheta_hi = 0.3\n")
    (tmp_path / "tiny.toml").write_text(cfg_text)
    rows = sedonset.threshold(sedonset.Config(str(tmp_path / "tiny.toml")), re_star=[10], out=str(tmp_path / "py"),
                              jobs=2)
    assert cli("threshold", str(tmp_path / "tiny.toml"), "--re-star", "10", "--out", str(tmp_path / "cli"),
               "--quiet", "--no-plot").returncode == 0
    assert (tmp_path / "py" / "threshold.csv").read_bytes() == (tmp_path / "cli" / "threshold.csv").read_bytes()
    assert len(rows) == 1
    row = rows[0]
    assert row["re_star"] == 10.0 and row["state"] == "bracketed"
    assert row["theta_lo"] < row["theta_c"] < row["theta_hi"]
    with pytest.raises(sedonset.ConfigError):
        sedonset.threshold(sedonset.Config("S-1-quick", {"study.members": 0}), out=str(tmp_path / "bad"))


def test_an_onset_run_from_python_returns_its_ramp(tmp_path):
    text = TINY.replace("theta = 0.3\n", "").replace("t_max = 5.0", 'protocol = "onset"\nt_max = 60.0') + (
        "[onset]\ntheta_prep = 0.06\ntheta_max = 0.6\ndwell = 2.0\nhold_max = 5.0\n")
    r = sedonset.run(sedonset.Config.from_text(text, name="tiny-onset"), out=str(tmp_path / "onset"))
    assert r["exit_code"] == 0
    s = r["summary"]
    assert s["protocol"] == "onset" and s["status"] == "mobilised"
    ramp = r["ramp"]
    assert ramp["phase"][0] in ("dwell", "hold")  # a text column stays a list
    assert ramp["theta"].max() == pytest.approx(s["theta_f"], rel=1e-9)
    assert (tmp_path / "onset" / "bed.ckpt").exists()
