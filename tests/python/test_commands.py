"""verify, check_certificate, adversary, replay, tune and campaign on small settings."""
import json

import numpy as np
import pytest

import auvform
from conftest import no_temporary_files


@pytest.fixture(scope="module")
def certificate(tmp_path_factory):
    out = tmp_path_factory.mktemp("verify")
    return auvform.verify(out_dir=str(out), budget=10), out


def test_verify_gives_a_typed_certificate(certificate):
    cert, out = certificate
    assert not cert.partial
    written = json.loads((out / "certificate.json").read_text())
    assert [o.id for o in cert.obligations] == [o["id"] for o in written["obligations"]]
    assert cert.to_json()["summary"] == written["summary"] == cert.summary
    o4 = cert["O4.ultimate_bound"]
    assert o4.verdict in ("PROVED", "REFUTED", "INCONCLUSIVE") and o4.verdict == cert.verdicts[o4.id]
    statuses = {h.status for o in cert.obligations for h in o.hypotheses}
    assert "PROVED" in statuses and statuses <= {"PROVED", "REFUTED", "INCONCLUSIVE", "ASSUMED"}
    assert all(isinstance(o.margin, float) for o in cert.obligations)
    with pytest.raises(ValueError, match=r"obligation 'O4.ultimate_bond' is unknown; did you mean 'O4.ultimate_bound'\?"):
        cert["O4.ultimate_bond"]
    assert no_temporary_files(out) == []


def test_check_certificate_accepts_verify_output_and_rejects_a_tampered_one(certificate, tmp_path):
    cert, out = certificate
    report = auvform.check_certificate(str(out / "certificate.json"))
    assert report.accepted and report.problems == [] and len(report.accepted_ids) == len(cert.obligations)
    doc = cert.to_json()
    doc["obligations"][0]["margin"] = 1e9
    (tmp_path / "tampered.json").write_text(json.dumps(doc))
    assert not auvform.check_certificate(str(tmp_path / "tampered.json")).accepted
    (tmp_path / "not.json").write_text("{")
    with pytest.raises(auvform.CertificateError, match="not.json"):
        auvform.check_certificate(str(tmp_path / "not.json"))
    assert auvform.Certificate.from_file(str(out / "certificate.json")).verdicts == cert.verdicts


def small_adversary_scenario():
    sc = auvform.Scenario.default()
    sc.update({"integrator.t_final": 50, "adversary.start": 40, "adversary.horizon": 50, "adversary.knot_dt": 5,
               "adversary.window": 4, "adversary.channels": ["u"]})
    return sc


def test_adversary_then_replay_reproduces_its_j(tmp_path):
    sc = small_adversary_scenario()
    r = auvform.adversary(sc, out_dir=str(tmp_path), optimizers=["random"], time_limit=1.0, gradient_check=False)
    assert r.best_method == "random" and r.J > 0 and r.o6_verdict in ("NOT REFUTED", "REFUTED", "INCONCLUSIVE")
    assert r.witness.shape[1] == len(r.witness_columns) and r.witness.shape[0] > 0
    assert np.isfinite(r.parameters).all()
    assert json.loads((tmp_path / "adversary.json").read_text()) == r.to_json()
    (tmp_path / "scenario.yaml").write_text(sc.text)
    replayed = auvform.replay(str(tmp_path / "scenario.yaml"), str(tmp_path / "worst_disturbance.csv"))
    assert replayed.reproduced and replayed.relative <= 1e-9 and replayed.J == pytest.approx(r.J, rel=1e-9)


def test_adversary_names_the_nearest_objective_and_optimizer():
    with pytest.raises(ValueError, match=r"objective 'peek' is unknown; did you mean 'peak'\?"):
        auvform.adversary(objective="peek")
    with pytest.raises(ValueError, match=r"optimizer 'nelder' is unknown; did you mean 'neldermead'\?"):
        auvform.adversary(optimizers=["nelder"])


def test_tune_on_tiny_settings(tmp_path):
    r = auvform.tune(out_dir=str(tmp_path), evaluations=4, budget=2, adversary_time_limit=0)
    assert (tmp_path / "tune.json").exists()
    assert r.to_json() == json.loads((tmp_path / "tune.json").read_text())
    if r.found:
        assert r.tuned_scenario.name and np.isfinite(r.late_error)
    with pytest.raises(ValueError, match=r"did you mean 'tracking'\?"):
        auvform.tune(objective="trackin")


def test_campaign_of_three_short_samples(tmp_path):
    (tmp_path / "c.yaml").write_text(
        "campaign:\n  name: tiny\n  scenario: builtin\n  samples: 3\n  seed: 7\n  t_final: 20\n"
        "  analyses: [simulate]\n  vary:\n    - field: initial.x\n      distribution: {uniform: [-2, 2]}\n")
    r = auvform.campaign(str(tmp_path / "c.yaml"), out_dir=str(tmp_path / "out"))
    assert r.ok == 3 and r.late_errors.shape == (3,) and np.isfinite(r.late_errors).all()
    assert [s["k"] for s in r.samples] == [0, 1, 2]
    assert r.to_json()["campaign"] == "tiny" or "tiny" in json.dumps(r.to_json())
    assert (tmp_path / "out" / "samples.csv").exists()
