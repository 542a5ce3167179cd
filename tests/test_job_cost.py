"""Every job's log ends with its cost line (flexarm.studies.workflow.logged)."""

import json
import time

import pytest

from flexarm.studies.workflow import job_cost, logged


def _cost_line(path):
    lines = [ln for ln in path.read_text().splitlines() if ln.startswith("INFO cost ")]
    assert len(lines) == 1, path.read_text()
    return json.loads(lines[0].removeprefix("INFO cost "))


def test_cost_line_splits_startup_from_work(tmp_path):
    log = tmp_path / "job.log"
    with logged(log) as log_line:
        log_line("working")
        t = time.process_time()
        while time.process_time() - t < 0.2:      # burn 0.2 CPU-s inside the job
            pass
    cost = _cost_line(log)
    assert set(cost) == {"startup_cpu", "startup_wall", "job_cpu", "job_wall", "start", "end"}
    assert cost["job_cpu"] >= 0.19
    assert cost["job_wall"] >= cost["job_cpu"] * 0.5
    assert cost["startup_cpu"] > 0          # the interpreter and pytest's imports came first
    assert "working" in log.read_text()


def test_cost_line_written_when_the_job_fails(tmp_path):
    log = tmp_path / "job.log"
    with pytest.raises(RuntimeError), logged(log):
        raise RuntimeError("boom")
    text = log.read_text()
    assert "job failed" in text and "boom" in text
    assert _cost_line(log)["job_cpu"] >= 0


def test_job_cost_measures_from_the_split():
    t0 = time.time()
    cost = job_cost(t0, 0.0)
    assert cost["job_cpu"] > 0 and cost["end"] >= t0 - 0.001     # rounded to ms
    if cost["start"] is not None:           # /proc present: the process started before now
        # (the start is read from /proc in clock ticks against the boot clock, which may
        # drift from time.time() by a fraction of a second)
        assert cost["start"] <= t0 + 1.0, cost
        assert cost["startup_wall"] >= -1.0, cost


def test_a_job_times_its_phases(tmp_path):
    # a job that computes and draws says how its work splits (benchmarks/bench_workflow.py)
    log = tmp_path / "job.log"
    with logged(log) as job:
        for name, seconds in (("solve", 0.15), ("plot", 0.1), ("solve", 0.05)):
            with job.phase(name):
                t = time.process_time()
                while time.process_time() - t < seconds:
                    pass
    cost = _cost_line(log)
    assert list(cost["phases"]) == ["plot", "solve"]
    assert cost["phases"]["solve"] >= 0.19 and 0.09 <= cost["phases"]["plot"] < 0.2
    assert sum(cost["phases"].values()) <= cost["job_cpu"] + 1e-3
