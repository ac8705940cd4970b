"""auvform.Scenario: loading, key-path edits through the loader, and its errors."""
import pytest

import auvform
from conftest import SOURCE_DIR


def test_default_and_file_agree_on_the_shipped_default():
    builtin = auvform.Scenario.default()
    from_file = auvform.Scenario.from_file(str(SOURCE_DIR / "scenarios" / "paper_default.yaml"))
    assert builtin.name == from_file.name == "paper_default"
    assert builtin.hash == from_file.hash
    assert builtin.vehicle_names == ["leader", "follower1", "follower2", "follower3"]
    assert builtin.controller == "formation"
    assert builtin.t_final == 400


def test_from_yaml_error_is_a_scenario_error_with_line_and_column():
    with pytest.raises(auvform.ScenarioError) as info:
        auvform.Scenario.from_yaml("name: x\nseed: [1\n", name="bad.yaml")
    assert isinstance(info.value, ValueError)
    assert str(info.value).startswith("bad.yaml:3:1: YAML syntax error")


def test_loader_error_has_the_cli_message(tmp_path, cli):
    import subprocess
    bad = tmp_path / "bad.yaml"
    text = (SOURCE_DIR / "scenarios" / "paper_default.yaml").read_text().replace("kp: 40 ", "kp: -3 ")
    bad.write_text(text)
    with pytest.raises(auvform.ScenarioError) as info:
        auvform.Scenario.from_file(str(bad))
    cli_run = subprocess.run([cli, "validate", str(bad)], capture_output=True, text=True)
    assert cli_run.returncode == 2
    assert str(info.value) == cli_run.stderr.strip()
    assert ":44:" in str(info.value) and "expected a positive number (N)" in str(info.value)


def test_get_and_set_go_through_the_loader():
    sc = auvform.Scenario.default()
    assert sc.get("defaults.control.kp") == 40
    assert sc.get("vehicles[1].initial.psi") == 0.8
    sc.set("defaults.control.kp", 55.5)
    sc.set("vehicles.1.initial.psi", 0.25)
    assert sc.get("defaults.control.kp") == 55.5
    assert sc.get("vehicles[1].initial.psi") == 0.25
    assert sc.path.endswith("(edited)")
    assert sc.hash != auvform.Scenario.default().hash
    edited = sc.with_values({"defaults.disturbance.u.offset": 0.0})
    assert edited.get("defaults.disturbance.u.offset") == 0 and sc.get("defaults.disturbance.u.offset") == 10


def test_a_refused_value_raises_scenario_error_and_keeps_the_scenario():
    sc = auvform.Scenario.default()
    with pytest.raises(auvform.ScenarioError, match=r"key 'defaults.control.kp': value '-1' — expected a positive number"):
        sc.set("defaults.control.kp", -1)
    assert sc.get("defaults.control.kp") == 40


def test_an_unknown_key_names_the_nearest():
    sc = auvform.Scenario.default()
    with pytest.raises(KeyError, match=r"did you mean 'kp'\?"):
        sc.set("defaults.control.kpp", 3)
    with pytest.raises(KeyError, match=r"did you mean 'defaults'\?"):
        sc.get("defualts.control.kp")
    with pytest.raises(KeyError, match="is a list of 4 items"):
        sc.get("vehicles[7].name")
