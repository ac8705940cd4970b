"""auvform.simulate and lyapunov: zero-copy arrays, the CLI's files, arguments."""
import json
import subprocess

import numpy as np
import pytest

import auvform
from conftest import no_temporary_files


def test_arrays_are_views_of_the_result_buffer(short_scenario):
    r = auvform.simulate(short_scenario)
    rows = len(r.time)
    assert rows == 401 and r.time[0] == 0.0 and r.time[-1] == pytest.approx(40.0)
    for name, shape in [("states", (4, 10)), ("tau_c", (4, 3)), ("tau_s", (4, 3)), ("tau_w", (4, 5)),
                        ("errors", (4, 3)), ("zeta", (4, 3)), ("zeta_d", (4, 3)), ("nn_norms", (4, 2)),
                        ("rho_hat", (4,)), ("saturated", (4, 3))]:
        a = getattr(r, name)
        assert a.shape == (rows,) + shape, name
        assert a.base is not None and not a.flags.owndata and not a.flags.writeable, name
        assert np.shares_memory(a, r.table), name
    assert np.shares_memory(r.errors, r.errors)
    assert np.array_equal(r.errors, r.zeta - r.zeta_d)
    # The array keeps the result alive.
    errors = auvform.simulate(short_scenario).errors
    assert np.isfinite(errors).all() and errors.shape == (rows, 4, 3)


def test_figures_match_the_summary(short_scenario):
    r = auvform.simulate(short_scenario)
    s = r.summary()
    assert r.status == s["status"] == "ok" and r.ok and r.error is None
    assert r.late_error == max(v["late_error_max"] for v in s["vehicles"])
    late = np.linalg.norm(r.errors[r.time >= 20.0], axis=2).max()
    assert late == pytest.approx(r.late_error, rel=1e-12)
    assert r.steps == 4000 and r.t_end == pytest.approx(40.0)
    assert r.columns[0] == "t[s]" and r.table.shape == (401, len(r.columns))


def test_files_are_the_cli_files(tmp_path, cli):
    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    auvform.simulate(out_dir=str(py_dir))
    subprocess.run([cli, "simulate", "--out", str(cli_dir)], check=True, capture_output=True)
    assert (py_dir / "trajectory.csv").read_bytes() == (cli_dir / "trajectory.csv").read_bytes()
    py_summary, cli_summary = (json.loads((d / "summary.json").read_text()) for d in (py_dir, cli_dir))
    assert py_summary.pop("wall_time") > 0 and cli_summary.pop("wall_time") > 0  # the only timing in the file
    assert py_summary == cli_summary
    assert sorted(p.name for p in py_dir.iterdir()) == sorted(p.name for p in cli_dir.iterdir())
    assert no_temporary_files(py_dir) == []


def test_open_loop_runs_have_no_controller_columns():
    from conftest import SOURCE_DIR
    r = auvform.simulate(str(SOURCE_DIR / "scenarios" / "open_loop_step.yaml"))
    assert r.late_error is None and r.states.shape[1] == len(r.vehicle_names)
    with pytest.raises(AttributeError, match="no 'e_' columns"):
        r.errors


def test_callback_sees_the_simulated_time(short_scenario):
    seen = []
    auvform.simulate(short_scenario, callback=seen.append)
    assert 90 <= len(seen) <= 101 and seen == sorted(seen) and seen[-1] >= 39.5


def test_unknown_keyword_names_the_nearest():
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'out_dri'; did you mean 'out_dir'\?"):
        auvform.simulate(out_dri="x")
    with pytest.raises(TypeError, match="scenario: expected an auvform.Scenario"):
        auvform.simulate(3)


def test_lyapunov_writes_the_cli_files(short_scenario, tmp_path):
    r = auvform.lyapunov(short_scenario, out_dir=str(tmp_path))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lyapunov.csv", "lyapunov.json"]
    written = json.loads((tmp_path / "lyapunov.json").read_text())
    assert written["scenario"] == "paper_default" and written["status"] == "ok"
    assert set(r.fleet_verdicts) == {"envelope", "A0", "A_NN", "A_rho"}
    assert r.to_json()["vehicles"] == written["vehicles"]
    assert r.simulation.late_error > 0
