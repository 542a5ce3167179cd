"""Interrupted and damaged runs recover (issue 10): a run killed with SIGKILL at a random
moment, then rerun with the README command, ends identical to a clean run; truncated
intermediate files are rebuilt, overwritten ones named with the command that rebuilds
them; a damaged reference is a FAIL both in the report and for `snakemake diff`; bad
configs stop Snakemake in one line before any job.

The random moment is drawn from a seed printed with any failure; set FLEXARM_FAULT_SEED to
replay it.
"""

import os
import random
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
from _workflow import BIN, make_workdir, readme_command


def run(wd, *args):
    return subprocess.run(readme_command(*args), cwd=wd, capture_output=True, text=True,
                          check=False)


def flexarm_diff(a, b):
    return subprocess.run([str(BIN / "flexarm"), "diff", str(a), str(b)], capture_output=True,
                          text=True, check=False)


def outputs(wd: Path) -> dict[str, bytes]:
    """The reported numbers and the figures: what must be identical to a clean run."""
    files = sorted((wd / "results" / "snapshot").iterdir())
    files += sorted((wd / "results" / "report" / "figures").glob("*.svg"))
    return {str(p.relative_to(wd)): p.read_bytes() for p in files}


def assert_like_clean(wd: Path, clean: Path, context: str):
    diff = flexarm_diff(clean / "results" / "snapshot", wd / "results" / "snapshot")
    assert diff.returncode == 0, f"{context}\n{diff.stdout[-2000:]}{diff.stderr[-2000:]}"
    assert outputs(wd) == outputs(clean), context
    assert not list((wd / "results").rglob("*.tmp")), context
    assert not list((wd / ".snakemake" / "locks").glob("*")), context


@pytest.fixture()
def clean(small_workflow):
    """The shared clean run of the small workflow (tests/_workflow.py): every kind of job."""
    return small_workflow


@pytest.mark.slow
def test_killed_run_resumes_with_the_readme_command(clean, tmp_path):
    clean_dir, duration = clean
    seed = int(os.environ.get("FLEXARM_FAULT_SEED") or random.SystemRandom().randrange(2**32))
    delay = random.Random(seed).uniform(0.5, 0.9 * duration)
    context = f"killed at {delay:.1f} s of a {duration:.0f} s run (FLEXARM_FAULT_SEED={seed})"
    wd = make_workdir(tmp_path / "killed")
    proc = subprocess.Popen(readme_command(), cwd=wd, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        proc.wait(timeout=delay)
        context += " (it had finished)"
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)  # the run and every job it started
        proc.wait()
    res = run(wd)
    assert res.returncode == 0, f"{context}\n{res.stderr[-3000:]}"
    assert_like_clean(wd, clean_dir, context)


def _copy(clean_dir: Path, dest: Path) -> Path:
    shutil.copytree(clean_dir, dest, symlinks=True)
    return dest


@pytest.mark.slow
def test_truncated_files_are_rebuilt_by_a_plain_rerun(clean, tmp_path):
    clean_dir, _ = clean
    wd = _copy(clean_dir, tmp_path / "wd")
    damaged = [wd / "results" / "chunks" / "sweep" / "published" / "0001.nc",
               wd / "results" / "studies" / "table3.nc",
               wd / "results" / "resonance" / "sweep-up" / "0000.json"]
    for path in damaged:
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 3])
    res = run(wd)
    assert res.returncode == 0, res.stderr[-3000:]
    for path in damaged:
        assert f"removed {path.relative_to(wd)}: " in res.stderr
    assert_like_clean(wd, clean_dir, "after truncating three intermediate files")


@pytest.mark.slow
def test_overwritten_file_is_named_with_the_command_that_rebuilds_it(clean, tmp_path):
    clean_dir, _ = clean
    wd = _copy(clean_dir, tmp_path / "wd")
    path = wd / "results" / "studies" / "sweep.nc"
    data = path.read_bytes()
    path.write_bytes(data[:64] + bytes(len(data) - 64))  # same length: the header check passes
    os.utime(path, (time.time() + 5, time.time() + 5))  # newer than what was made from it
    res = run(wd)
    assert res.returncode != 0
    fix = "snakemake --cores 2 --forcerun results/studies/sweep.nc"
    logs = "".join(p.read_text() for p in (wd / "logs").rglob("*.log"))
    assert "results/studies/sweep.nc is damaged" in logs and fix in logs
    res = run(wd, "--forcerun", "results/studies/sweep.nc")
    assert res.returncode == 0, res.stderr[-3000:]
    assert_like_clean(wd, clean_dir, "after the named command")


@pytest.mark.slow
def test_damaged_reference_fails_in_the_report_and_for_snakemake_diff(clean, tmp_path):
    clean_dir, _ = clean
    wd = _copy(clean_dir, tmp_path / "wd")
    # an accepted reference: the report and `snakemake diff` PASS against it
    # (tests/test_workflow.py::test_changes_page_against_a_reference); then one of its files
    # is truncated
    accepted = subprocess.run([str(BIN / "flexarm"), "accept"], cwd=wd, capture_output=True,
                              text=True, check=False)
    assert accepted.returncode == 0, accepted.stderr
    assert flexarm_diff(wd / "report" / "reference", wd / "results" / "snapshot").returncode == 0

    def headline():
        html = (wd / "results" / "report" / "index.html").read_text()
        return html.split("Changes against the reference</a> — ", 1)[1].split("<", 1)[0]

    csv = wd / "report" / "reference" / "study.sweep.csv"
    csv.write_bytes(csv.read_bytes()[:200])
    assert run(wd).returncode == 0  # the report is built, and says FAIL
    assert headline().startswith("FAIL: cannot compare: report/reference/study.sweep.csv")
    assert run(wd, "diff").returncode != 0
    assert flexarm_diff(wd / "report" / "reference", wd / "results" / "snapshot").returncode == 2


@pytest.mark.slow
# Through Snakemake: a bad config stops it in one line, without a traceback and before any
# job, and a config it must accept runs. Each kind of bad config is checked by the same
# function in tests/test_config.py.
@pytest.mark.parametrize("text, outcome", [
    ("published_tables: data/nowhere.yaml\n",
     "config.published_tables: file 'data/nowhere.yaml' does not exist"),
    ("tolerance: 1e-3\npoints_per_job: 1e1\n", None),
])
def test_config_through_snakemake(tmp_path, text, outcome):
    wd = make_workdir(tmp_path, {})
    (wd / "config" / "config.yaml").write_text(text)
    res = run(wd, "-n")
    if outcome is None:
        assert res.returncode == 0, res.stderr[-2000:]
    else:
        said = res.stdout + res.stderr
        assert res.returncode != 0 and f"Invalid configuration: {outcome}" in said
        assert "Traceback" not in said
    assert not (wd / "results").exists()
