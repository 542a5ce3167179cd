"""Benchmark the workflow: cold run, no-op rerun, and a one-study edit, with the cost per phase.

Runs in temporary clones of this repository (committed state), with the snakemake of this
interpreter's environment. Targets on the 2-core machine, for Tables 1-5 and the report
(the config's studies only: no mode-shape or resonance figures): cold run <= 30 s, no-op
<= 3 s; an edit of one study's grid reruns only that study's jobs and the report. Then the
whole default workflow (every table and figure, the numerical check of the resonance, the
report) is timed cold (targets: <= 40 s wall, <= 60 CPU-s on 2 idle cores) and as a no-op
(<= 2 s).

Every run prints wall seconds and CPU seconds (user + system of snakemake and all its job
processes: ``resource.getrusage(RUSAGE_CHILDREN)``). After a cold run, a table per phase
(solve: the eigenvalue studies; figures: the figure datasets; integrate: the resonance
check's sweeps and their merge; plot: the drawing, timed inside the study, figure and check
jobs that also draw, and the continuum plot; render: snapshot, diff and report) and per
rule, from the ``cost`` line each job writes at the end of its log
(:func:`flexarm.studies.workflow.logged`, whose ``phases`` split a job's work): jobs,
CPU seconds before the job's work (interpreter, Snakemake's preamble, imports) and in it,
and the wall seconds of the phase's own rules (the time during which one of them ran).
Snakemake's own CPU is the rest.

    python benchmarks/bench_workflow.py [--keep] [--skip-full]
"""

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")


#: Phase of each rule (the rule's log is logs/<rule>/... or logs/<rule>.log).
PHASES = {
    "solve": ("solve_chunk", "study", "study_with_table"),
    "figures": ("mode_shapes", "static_deflection", "resonance_figures", "assumptions"),
    "integrate": ("resonance_sweep", "resonance_check"),
    "plot": ("plot_continuum",),
    "render": ("report", "diff"),
}


def _cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(wd, *args):
    """Run snakemake --cores 2 in ``wd``; returns (wall s, CPU s of it and its jobs, output)."""
    t0, c0 = time.perf_counter(), _cpu_children()
    res = subprocess.run([SNAKEMAKE, "--cores", "2", *args], cwd=wd, capture_output=True,
                         text=True, check=False)
    dt, cpu = time.perf_counter() - t0, _cpu_children() - c0
    if res.returncode != 0:
        sys.exit(f"snakemake {' '.join(args)} failed:\n{res.stderr[-3000:]}")
    return dt, cpu, res.stdout + res.stderr


def phase_of(rule):
    for phase, rules in PHASES.items():
        if any(rule == r or (r.endswith("_") and rule.startswith(r)) for r in rules):
            return phase
    return "other"


def job_costs(wd):
    """``[(rule, cost dict)]`` from the cost lines of the job logs under ``wd/logs``."""
    out = []
    for log in sorted((wd / "logs").rglob("*.log")):
        rel = log.relative_to(wd / "logs")
        rule = rel.parts[0].removesuffix(".log")
        for line in log.read_text().splitlines():
            if line.startswith("INFO cost {"):
                out.append((rule, json.loads(line.split(" ", 2)[2])))
    return out


def _union(intervals):
    total, end = 0.0, -float("inf")
    for a, b in sorted(intervals):
        if b > end:
            total += b - max(a, end)
            end = b
    return total


def print_costs(wd, wall, cpu):
    """The per-phase and per-rule table of a cold run (from the jobs' cost lines).

    A job's start-up counts for its rule's phase (:data:`PHASES`); its work for the phases
    it timed itself (a study job: ``solve`` and ``plot``; a figure job: ``figures`` and
    ``plot``; the check: ``integrate`` and ``plot``), the rest of it for its rule's phase.
    Wall seconds are those of the phase's own rules (a job that also draws counts whole).
    """
    costs = job_costs(wd)
    rules = defaultdict(list)
    for rule, c in costs:
        rules[rule].append(c)
    phase_cpu = defaultdict(lambda: [0, 0.0, 0.0])   # jobs, start-up, work
    spans = defaultdict(list)
    for rule, c in costs:
        home = phase_of(rule)
        timed = c.get("phases", {})
        phase_cpu[home][0] += 1
        phase_cpu[home][1] += c["startup_cpu"]
        phase_cpu[home][2] += c["job_cpu"] - sum(timed.values())
        for name, sec in timed.items():
            phase_cpu[name][2] += sec
        if c["start"] is not None:
            spans[home].append((c["start"], c["end"]))
    print(f"  {'phase / rule':24s} {'jobs':>4s} {'start-up':>9s} {'work':>8s} {'CPU-s':>7s}"
          f" {'per job':>8s} {'wall s':>7s}")
    jobs_cpu = 0.0
    for phase in [*PHASES, "other"]:
        if phase not in phase_cpu:
            continue
        n, st, wk = phase_cpu[phase]
        jobs_cpu += st + wk
        per = f"{(st + wk) / n:8.2f}" if n else f"{'':8s}"
        print(f"  {phase:24s} {n:4d} {st:9.1f} {wk:8.1f} {st + wk:7.1f} {per} "
              f"{_union(spans[phase]):7.1f}")
        for rule in sorted(r for r in rules if phase_of(r) == phase):
            rc = rules[rule]
            st, wk = sum(c["startup_cpu"] for c in rc), sum(c["job_cpu"] for c in rc)
            parts = defaultdict(float)
            for c in rc:
                for name, sec in c.get("phases", {}).items():
                    parts[name] += sec
            split = ", ".join(f"{k} {v:.1f}" for k, v in sorted(parts.items()))
            print(f"    {rule:22s} {len(rc):4d} {st:9.1f} {wk:8.1f} {st + wk:7.1f} "
                  f"{(st + wk) / len(rc):8.2f}" + (f"   (work: {split})" if split else ""))
    n = len(costs)
    print(f"  {'all jobs':24s} {n:4d} {'':9s} {'':8s} {jobs_cpu:7.1f} {jobs_cpu / max(n, 1):8.2f}"
          f" {wall:7.1f}")
    print(f"  snakemake itself (the rest of {cpu:.1f} CPU-s): {cpu - jobs_cpu:.1f} CPU-s")


def planned(wd):
    _, _, out = run(wd, "-n")
    jobs, rule = [], None
    for line in out.splitlines():
        if line.strip().startswith(("rule ", "localrule ")):  # group jobs print indented
            rule = line.split()[1].rstrip(":")
            if rule in ("report", "all"):
                jobs.append((rule, ""))
        elif line.strip().startswith("wildcards:") and rule:
            jobs.append((rule, line.split(":", 1)[1].strip()))
    return jobs


def _load():
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keep", action="store_true", help="keep the temporary clone")
    ap.add_argument("--skip-full", action="store_true", help="time Tables 1-5 only")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="flexarm-bench-"))
    wd = tmp / "repo"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(wd)], check=True)
    full = yaml.safe_load((wd / "config" / "config.yaml").read_text())
    tables_only = {k: v for k, v in full.items() if k not in ("mode_shapes", "resonance")}
    tables_only["resonance"] = {"figures": {}, "check": {"enabled": False}}
    tolerances = (tables_only.get("tolerances") or {}).get("datasets")
    if tolerances:  # only those of datasets this config still makes
        tables_only["tolerances"]["datasets"] = {
            k: v for k, v in tolerances.items() if k.startswith(("study.", "table."))}
    (wd / "config" / "config.yaml").write_text(yaml.safe_dump(tables_only, sort_keys=False))
    print(f"load average (1, 5, 15 min) at the start: {_load()}")
    cold, cold_cpu, _ = run(wd)
    noop, noop_cpu, _ = run(wd)
    cfg_path = wd / "config" / "config.yaml"
    cfg = yaml.safe_load(cfg_path.read_text())
    cfg["studies"]["table1"]["values"].append(25)
    cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    jobs = planned(wd)
    edit, edit_cpu, _ = run(wd)
    studies = sorted({w.split(",")[0] for _, w in jobs if w.startswith("study=")})
    print("Tables 1-5 and the report (studies only):")
    print(f"cold run:                    {cold:6.1f} s wall {cold_cpu:6.1f} CPU-s  "
          "(target <= 30 s)")
    print(f"no-op rerun:                 {noop:6.1f} s wall {noop_cpu:6.1f} CPU-s  "
          "(target <= 3 s)")
    print(f"after editing table1's grid: {edit:6.1f} s wall {edit_cpu:6.1f} CPU-s  "
          f"jobs rerun: {len(jobs)}")
    for rule, w in jobs:
        print(f"    {rule:14s} {w}")
    print(f"studies touched by the edit: {', '.join(studies)}  "
          f"({'only table1' if studies == ['study=table1'] else 'MORE THAN table1'})")
    if not args.skip_full:
        wd2 = tmp / "full"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(wd2)], check=True)
        full_cold, full_cpu, _ = run(wd2)
        print("The whole default workflow (Tables 1-5, Figs. 3-15, numerical check, report):")
        print(f"cold run:                    {full_cold:6.1f} s wall {full_cpu:6.1f} CPU-s  "
              f"(targets <= 40 s, <= 60 CPU-s)")
        print_costs(wd2, full_cold, full_cpu)
        full_noop, noop_cpu, _ = run(wd2)
        print(f"no-op rerun:                 {full_noop:6.1f} s wall {noop_cpu:6.1f} CPU-s  "
              f"(target <= 2 s)")
    print(f"load average (1, 5, 15 min) at the end: {_load()}")
    if args.keep:
        print(f"kept {tmp}")
    else:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
