"""Ctrl-C during a long call raises KeyboardInterrupt; the files written are whole."""
import json
import os
import signal
import subprocess
import sys

from conftest import no_temporary_files

CHILD = r"""
import sys, auvform
sc = auvform.Scenario.default()
sc.update({"integrator.t_final": 40000})
started = []
def tick(t):
    if not started:
        started.append(t)
        print("started", flush=True)
try:
    auvform.simulate(sc, out_dir=sys.argv[1], callback=tick)
except KeyboardInterrupt as e:
    print("KeyboardInterrupt:", e, flush=True)
    sys.exit(130)
print("finished", flush=True)
"""


def test_sigint_stops_a_simulation(tmp_path):
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(tmp_path)], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    assert child.stdout.readline().strip() == "started"
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 130, out
    assert "KeyboardInterrupt: interrupted by SIGINT at t = " in out
    assert no_temporary_files(tmp_path) == []
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["partial"] is True
    assert summary["integrator"]["t_end"] < 40000
