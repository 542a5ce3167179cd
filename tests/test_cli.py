"""`flexarm eigen`: plain and JSON output, errors on stderr with exit status 2."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from flexarm import cli
from flexarm.physics import modal


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_eigen_json_is_one_object(capsys):
    code, out, err = run(capsys, "eigen", "--alpha-m2", "0.5", "--chi", "2", "--json")
    assert code == 0 and err == ""
    obj = json.loads(out)
    assert set(obj) == {"beta_bar", "model", "params"}
    assert obj["model"] == "published"
    assert obj["params"] == {"alpha_m1": 1.0, "alpha_m2": 0.5, "alpha_M": 1.0, "alpha_L": 1.0,
                             "chi": 2.0}
    assert obj["beta_bar"] == pytest.approx(list(modal.eigenvalues(alpha_m2=0.5, chi=2)), abs=0)


def test_eigen_plain_modes_and_model(capsys):
    code, out, _ = run(capsys, "eigen", "--modes", "3", "--model", "consistent", "--chi", "0.5")
    assert code == 0
    lines = out.strip().splitlines()
    assert lines[0].startswith("model consistent") and len(lines) == 4
    assert float(lines[1].split("=")[1]) == pytest.approx(
        modal.eigenvalues(chi=0.5, model="consistent")[0], abs=1e-10)


@pytest.mark.parametrize("argv, message", [
    (["eigen", "--alpha-M", "0"], "alpha_M must be > 0"),
    (["eigen", "--alpha-m1", "-1"], "alpha_m1 must be >= 0"),
    (["eigen", "--chi", "nan"], "chi must be finite"),
    (["eigen", "--modes", "0"], "--modes must be >= 1"),
    (["eigen", "--model", "other"], "invalid choice: 'other'"),
    (["eigen", "--alpha-L", "abc"], "invalid float value: 'abc'"),
    (["nosuch"], "invalid choice"),
])
def test_errors_go_to_stderr_with_status_2(capsys, argv, message):
    with pytest.raises(SystemExit) as exc:
        code = cli.main(argv)
        raise SystemExit(code)
    out, err = capsys.readouterr()
    assert exc.value.code == 2
    assert message in err and out == ""


def test_console_script_installed():
    exe = shutil.which("flexarm", path=str(Path(sys.executable).parent))
    assert exe, "pip install should put the flexarm console script beside the interpreter"
    res = subprocess.run([exe, "eigen", "--json"], capture_output=True, text=True, check=True)
    assert json.loads(res.stdout)["beta_bar"][0] == pytest.approx(0.740816, abs=6e-7)
    bad = subprocess.run([exe, "eigen", "--chi", "-1"], capture_output=True, text=True,
                         check=False)
    assert bad.returncode == 2 and "chi" in bad.stderr and bad.stdout == ""


def test_module_invocation():
    res = subprocess.run([sys.executable, "-m", "flexarm", "eigen", "--modes", "1", "--json"],
                         capture_output=True, text=True, check=True)
    assert len(json.loads(res.stdout)["beta_bar"]) == 1


def test_resonance_json(capsys):
    code, out, err = run(capsys, "resonance", "--json")
    assert code == 0 and err == ""
    obj = json.loads(out)
    for key in ("Omega1", "Omega2", "alpha1", "alpha2", "alpha3", "k", "Gamma"):
        assert isinstance(obj[key], float)
    assert obj["Omega2"] / obj["Omega1"] == pytest.approx(2.989, abs=5e-4)    # SPEC section 6
    sn = obj["saddle_nodes"]
    assert len(sn) == 2 and set(sn[0]) == {"sigma", "b"}
    assert sn[0]["sigma"] > sn[1]["sigma"] and sn[0]["b"] < sn[1]["b"]     # jump-up first


def test_resonance_plain_and_errors(capsys):
    code, out, _ = run(capsys, "resonance", "--alpha-m2", "1.5")
    assert code == 0 and "jump-up (B)" in out and "jump-down (E)" in out
    code, out, err = run(capsys, "resonance", "--damping", "-1")
    assert code == 2 and out == "" and "mu2" in err


@pytest.mark.parametrize("command", [["eigen", "--json"], ["eigen"], ["resonance", "--json"]])
def test_a_reader_that_goes_away_gets_no_traceback(command):
    # `flexarm eigen --json | head -c 1`: the pipe's reader is gone before flexarm writes
    read, write = os.pipe()
    os.close(read)
    try:
        res = subprocess.run([sys.executable, "-m", "flexarm", *command], stdout=write,
                             stderr=subprocess.PIPE, text=True, check=False)
    finally:
        os.close(write)
    assert res.returncode == 1, res.stderr
    assert "Traceback" not in res.stderr and "BrokenPipeError" not in res.stderr, res.stderr
