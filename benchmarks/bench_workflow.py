"""Benchmark the workflow: cold run, no-op rerun, and a one-study edit.

Runs in temporary clones of this repository (committed state), with the snakemake of this
interpreter's environment. Targets on the 2-core machine, for Tables 1-5 and the report
(the config's studies only: no mode-shape or resonance figures): cold run <= 30 s, no-op
<= 3 s; an edit of one study's grid reruns only that study's jobs and the report. Then the
whole default workflow (every table and figure, and the ~2-minute numerical check of the
resonance) is timed cold and as a no-op.

    python benchmarks/bench_workflow.py [--keep] [--skip-full]
"""

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")


def run(wd, *args):
    t0 = time.perf_counter()
    res = subprocess.run([SNAKEMAKE, "--cores", "2", *args], cwd=wd, capture_output=True,
                         text=True)
    dt = time.perf_counter() - t0
    if res.returncode != 0:
        sys.exit(f"snakemake {' '.join(args)} failed:\n{res.stderr[-3000:]}")
    return dt, res.stdout + res.stderr


def planned(wd):
    _, out = run(wd, "-n")
    jobs, rule = [], None
    for line in out.splitlines():
        if line.startswith(("rule ", "localrule ")):
            rule = line.split()[1].rstrip(":")
            if rule in ("report", "all", "snapshot", "diff_reference"):
                jobs.append((rule, ""))
        elif line.strip().startswith("wildcards:") and rule:
            jobs.append((rule, line.split(":", 1)[1].strip()))
    return jobs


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
    (wd / "config" / "config.yaml").write_text(yaml.safe_dump(tables_only, sort_keys=False))
    cold, _ = run(wd)
    noop, _ = run(wd)
    cfg_path = wd / "config" / "config.yaml"
    cfg = yaml.safe_load(cfg_path.read_text())
    cfg["studies"]["table1"]["values"].append(25)
    cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    jobs = planned(wd)
    edit, _ = run(wd)
    studies = sorted({w.split(",")[0] for _, w in jobs if w.startswith("study=")})
    print("Tables 1-5 and the report (studies only):")
    print(f"cold run:                         {cold:6.1f} s   (target <= 30 s)")
    print(f"no-op rerun:                      {noop:6.1f} s   (target <= 3 s)")
    print(f"after editing table1's grid:      {edit:6.1f} s   jobs rerun: {len(jobs)}")
    for rule, w in jobs:
        print(f"    {rule:14s} {w}")
    print(f"studies touched by the edit: {', '.join(studies)}  "
          f"({'only table1' if studies == ['study=table1'] else 'MORE THAN table1'})")
    if not args.skip_full:
        wd2 = tmp / "full"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(wd2)], check=True)
        full_cold, _ = run(wd2)
        full_noop, _ = run(wd2)
        print("The whole default workflow (Tables 1-5, Figs. 3-15, numerical check, report):")
        print(f"cold run:                         {full_cold:6.1f} s")
        print(f"no-op rerun:                      {full_noop:6.1f} s   (target <= 3 s)")
    if args.keep:
        print(f"kept {tmp}")
    else:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
