"""The CLI never ends in an unhandled exception, and an interrupted run leaves nothing that
looks complete."""

import json
import os
import signal
import subprocess
import sys
import time

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bilateral.cli.main import main

KEYS = [
    "simulation.duration", "simulation.dt", "simulation.substeps", "simulation.log_every",
    "master.masses", "master.lengths", "master.home", "master.mass_error", "slave.q0",
    "interaction.lambda", "interaction.alpha_m", "interaction.alpha_s",
    "interaction.alpha_0.amplitude", "controllers.master.M_d", "controllers.master.K_d",
    "controllers.master.adaptation", "controllers.master.gamma", "controllers.slave.B_d",
    "controllers.slave.k_g", "controllers.slave.switching", "controllers.slave.phi",
    "channel.kind", "channel.delay", "bogus", "simulation.bogus", "controllers.master.theta0",
]
scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=32).map(lambda v: repr(float(v))
                                                                .replace("inf", "inf")),
    st.integers(-5, 5).map(str),
    st.sampled_from(['"sign"', '"paper"', '"rod"', '"delay"', '"x"', "true", "[]", "[[1]]"]),
)
values = st.one_of(scalars, st.lists(scalars, min_size=1, max_size=4).map(
    lambda xs: "[" + ", ".join(xs) + "]"))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.sampled_from(KEYS), values), min_size=1, max_size=4))
def test_cli_never_raises(tmp_path_factory, overrides):
    out = tmp_path_factory.mktemp("h")
    args = ["run", "paper-fig4", "--out", str(out), "--no-figures", "--force",
            "--set", "simulation.duration=0.02"]
    for key, value in overrides:
        args += ["--set", f"{key}={value}".replace("nan", "nan")]
    status = main(args)  # an unhandled exception fails the test
    assert status in (0, 2, 3)
    if status == 0:
        assert json.loads((out / "metrics.json").read_text())["status"] == "ok"


def test_killed_run_leaves_no_complete_looking_output(tmp_path):
    out = tmp_path / "killed"
    env = dict(os.environ)
    proc = subprocess.Popen(
        [sys.executable, "-c", "from bilateral.cli.main import entry; entry()", "run",
         "paper-fig4", "--out", str(out), "--set", "simulation.duration=20000",
         "--set", "simulation.log_every=1000"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    time.sleep(4.0)  # past start-up, inside the 20,000 s simulation
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    assert proc.returncode != 0
    visible = sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) \
        if out.exists() else []
    assert "metrics.json" not in visible
    assert "trace.csv" not in visible
