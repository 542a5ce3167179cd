"""Scale benchmark: one 1-D study of 10^4, 10^5 and 10^6 points through the whole workflow.

Each size runs in a temporary clone of this repository (committed state) with a config that
holds one study (``chi`` from 0.25 to 4, the ``published`` model, 6 modes; no mode-shape or
resonance figures) and prints: planning time (``snakemake -n``), wall and CPU seconds of the
run, jobs, the largest peak RSS of any job (Snakemake's ``benchmark:`` files), bytes on disk
(study file, chunks, snapshot), the report's size, and the time and peak RSS of
``flexarm diff`` of the snapshot against a copy of itself. A cost model
``CPU = c0 + c_point * points + c_job * jobs`` is fitted by least squares over the sizes.

    python benchmarks/bench_scale.py [--sizes 10000 100000 1000000] [--models published ...]
                                     [--keep]

``--models published consistent continuum`` runs every model of the paper's config on the
grid (the issue's bound: peak RSS of any job within 1 GB for 10^6 points, 6 modes, all models).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
SNAKEMAKE = str(BIN / "snakemake")
FLEXARM = str(BIN / "flexarm")


def child_run(cmd, cwd, check=True):
    """Run ``cmd``; return (wall s, CPU s of it and its children, its peak RSS [MB], result).

    Measured with ``/usr/bin/time``-like accounting: the command runs under a small Python
    wrapper whose ``RUSAGE_CHILDREN`` is the command's alone.
    """
    wrapper = (
        "import resource, subprocess, sys, json\n"
        "r = subprocess.run(sys.argv[1:])\n"
        "u = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
        "print(json.dumps([u.ru_utime + u.ru_stime, u.ru_maxrss / 1024, r.returncode]),"
        " file=sys.stderr)\n"
        "sys.exit(r.returncode)\n"
    )
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-c", wrapper, *cmd], cwd=cwd, capture_output=True,
                         text=True, check=False)
    wall = time.perf_counter() - t0
    cpu, rss, code = json.loads(res.stderr.strip().splitlines()[-1])
    if check and code not in (0, 1):
        sys.exit(f"{' '.join(cmd)} failed ({code}):\n{res.stderr[-3000:]}")
    return wall, cpu, rss, res


def config(points, models=("published",)):
    return {
        "studies": {
            "scale": {
                "title": f"Scale benchmark, {points:,} points",
                "vary": ["chi"],
                "values": {"start": 0.25, "stop": 4.0, "num": points},
                "models": list(models),
                "n_modes": 6,
            }
        },
        "resonance": {"figures": {}, "check": {"enabled": False}},
    }


def peak_job_rss(wd):
    """Largest max_rss [MB] over the jobs' benchmark files, and the rule it came from."""
    best = (0.0, "")
    for tsv in (wd / "results" / "benchmarks").rglob("*.tsv"):
        lines = tsv.read_text().splitlines()
        if len(lines) < 2:
            continue
        head, row = lines[0].split("\t"), lines[1].split("\t")
        try:
            rss = float(row[head.index("max_rss")])
        except ValueError:
            continue
        if rss > best[0]:
            best = (rss, tsv.relative_to(wd / "results" / "benchmarks").parts[0])
    return best


def size_of(path):
    path = Path(path)
    if path.is_file():
        return path.stat().st_size
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file())


def bench(tmp, points, models=("published",)):
    wd = tmp / f"n{points}"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(wd)], check=True)
    cfg = yaml.safe_dump(config(points, models), sort_keys=False)
    (wd / "config" / "config.yaml").write_text(cfg)
    if (wd / "report" / "reference").exists():  # the paper's: a diff against it is noise
        shutil.rmtree(wd / "report" / "reference")
    plan, plan_cpu, _, res = child_run([SNAKEMAKE, "-n", "--cores", "2"], wd)
    totals = [ln.split()[-1] for ln in res.stdout.splitlines() if ln.startswith("total")]
    jobs = int(totals[-1]) if totals else -1
    wall, cpu, _, res = child_run([SNAKEMAKE, "--cores", "2"], wd)
    if res.returncode:
        sys.exit(res.stderr[-3000:])
    rss, rule = peak_job_rss(wd)
    ref = tmp / f"n{points}-reference"
    shutil.copytree(wd / "results" / "snapshot", ref)
    changes = tmp / f"n{points}-changes.json"
    dwall, dcpu, drss, _ = child_run(
        [FLEXARM, "diff", str(ref), str(wd / "results" / "snapshot"), "--json", str(changes)], wd
    )
    row = {
        "points": points,
        "plan_s": plan,
        "plan_cpu_s": plan_cpu,
        "wall_s": wall,
        "cpu_s": cpu,
        "jobs": jobs,
        "peak_rss_mb": rss,
        "peak_rss_rule": rule,
        "study_mb": size_of(wd / "results" / "studies") / 1e6,
        "chunks_mb": size_of(wd / "results" / "chunks") / 1e6,
        "snapshot_mb": size_of(wd / "results" / "snapshot") / 1e6,
        "report_kb": size_of(wd / "results" / "report" / "index.html") / 1e3,
        "diff_s": dwall,
        "diff_cpu_s": dcpu,
        "diff_rss_mb": drss,
        "diff_json_kb": changes.stat().st_size / 1e3,
        "changes_json_kb": size_of(wd / "results" / "report" / "changes.json") / 1e3,
    }
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--models", nargs="+", default=["published"],
                    choices=["published", "consistent", "continuum"])
    ap.add_argument("--keep", action="store_true", help="keep the temporary clones")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="flexarm-scale-"))
    print(f"models: {' '.join(args.models)}; machine: {os.cpu_count()} cores, "
          "load average before: "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    rows = []
    try:
        for n in args.sizes:
            rows.append(bench(tmp, n, args.models))
            r = rows[-1]
            print(f"{n:>9,} points: plan {r['plan_s']:.1f} s, run {r['wall_s']:.0f} s wall / "
                  f"{r['cpu_s']:.0f} s CPU, {r['jobs']} jobs, peak job RSS "
                  f"{r['peak_rss_mb']:.0f} MB ({r['peak_rss_rule']}), "
                  f"load {os.getloadavg()[0]:.2f}", flush=True)
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            print(f"kept {tmp}")
    cols = [
        ("points", "{:,}"), ("plan_s", "{:.1f}"), ("plan_cpu_s", "{:.1f}"),
        ("wall_s", "{:.0f}"), ("cpu_s", "{:.0f}"),
        ("jobs", "{}"), ("peak_rss_mb", "{:.0f}"), ("study_mb", "{:.1f}"),
        ("chunks_mb", "{:.1f}"), ("snapshot_mb", "{:.1f}"), ("report_kb", "{:.0f}"),
        ("diff_s", "{:.1f}"), ("diff_cpu_s", "{:.1f}"), ("diff_rss_mb", "{:.0f}"),
        ("diff_json_kb", "{:.0f}"), ("changes_json_kb", "{:.0f}"),
    ]
    print()
    print("| " + " | ".join(c for c, _ in cols) + " |")
    print("|" + "---:|" * len(cols))
    for r in rows:
        print("| " + " | ".join(f.format(r[c]) for c, f in cols) + " |")
    if len(rows) >= 3:
        a = np.array([[1.0, r["points"], r["jobs"]] for r in rows])
        coef, *_ = np.linalg.lstsq(a, np.array([r["cpu_s"] for r in rows]), rcond=None)
        print(f"\ncost model (least squares over {len(rows)} sizes): CPU s = {coef[0]:.1f} + "
              f"{coef[1] * 1e6:.1f} us x points + {coef[2]:.2f} s x jobs")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
