"""Helpers of the Snakemake workflow: the job log of a script, the source hash of the code."""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import resource
import sys
import time
from pathlib import Path

import flexarm

__all__ = ["COMPUTING", "JobLog", "job_cost", "logged", "source_hash"]

#: The code that computes results: the two subpackages, and the package's ``__init__.py``
#: (the version every dataset records).  A rule that writes results carries
#: ``source_hash(COMPUTING)``; one that draws or renders them, ``source_hash()``.
COMPUTING = ("__init__.py", "physics", "studies")


class JobLog:
    """What :func:`logged` yields: ``log(msg)`` writes a line to the job's log, and
    ``with log.phase("plot"):`` counts the CPU seconds of a block under a phase name
    (``solve``, ``figures``, ``integrate``, ``plot``, ``render``), so that a job that both
    computes and draws reports each part (the ``phases`` of its cost line)."""

    def __init__(self, logger):
        self._logger = logger
        self.phases = {}

    def __call__(self, msg, *args):
        self._logger.info(msg, *args)

    @contextlib.contextmanager
    def phase(self, name):
        cpu0 = _cpu()
        try:
            yield
        finally:
            self.phases[name] = round(self.phases.get(name, 0.0) + _cpu() - cpu0, 3)


@contextlib.contextmanager
def logged(path):
    """Send warnings, tracebacks and ``log(msg)`` lines of a script to ``path``.

    Yields a :class:`JobLog` ``log``: ``log(msg)`` writes a line, ``log.phase(name)`` times a
    part of the job.  An exception is written to the log and re-raised (so Snakemake marks
    the job failed and removes its outputs).  The last line is the job's cost
    (:func:`job_cost`): ``cost {json}`` with the CPU and wall seconds of the process before
    the ``with`` block (interpreter, Snakemake's preamble, the script's imports) and inside
    it, and the CPU seconds of each phase timed, read by ``benchmarks/bench_workflow.py``.
    """
    t_enter, cpu_enter = time.time(), _cpu()
    with open(path, "w") as fh:
        logging.basicConfig(stream=fh, level=logging.INFO, format="%(levelname)s %(message)s",
                            force=True)
        logging.captureWarnings(True)
        logger = logging.getLogger("flexarm")
        log = JobLog(logger)
        try:
            yield log
        except BaseException:
            logger.exception("job failed")
            raise
        finally:
            cost = job_cost(t_enter, cpu_enter)
            if log.phases:
                cost["phases"] = dict(sorted(log.phases.items()))
            logger.info("cost %s", json.dumps(cost))
            fh.flush()
            sys.stderr.flush()


def _cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def _process_start():
    """Wall-clock time (as :func:`time.time`) at which this process started, or None."""
    try:
        fields = Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()
        started = int(fields[19]) / os.sysconf("SC_CLK_TCK")     # field 22: starttime
        uptime = float(Path("/proc/uptime").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None
    return time.time() - (uptime - started)


def job_cost(t_enter, cpu_enter):
    """What this process has cost so far, split at (``t_enter``, ``cpu_enter``).

    Returns ``{"startup_cpu", "startup_wall", "job_cpu", "job_wall", "start", "end"}``:
    CPU seconds (user + system) and wall seconds before the split and after it, and the
    wall-clock times (:func:`time.time`) of the process's start (None where /proc is
    missing; the wall before the split then None too) and of now.
    """
    now, cpu = time.time(), _cpu()
    start = _process_start()
    return {"startup_cpu": round(cpu_enter, 3),
            "startup_wall": None if start is None else round(t_enter - start, 3),
            "job_cpu": round(cpu - cpu_enter, 3), "job_wall": round(now - t_enter, 3),
            "start": None if start is None else round(start, 3), "end": round(now, 3)}


def source_hash(subpackages=None, *, root=None):
    """sha256 (hex, first 16 digits) of the Python sources of flexarm or of some subpackages.

    Snakemake tracks a script's own code, not the package it imports: a rule with
    ``params: code=source_hash(COMPUTING)`` reruns when a module of ``flexarm.physics`` or
    ``flexarm.studies`` changes, one with ``code=source_hash()`` when any module does.  A
    new module is covered by the folder it is put in.

    Parameters
    ----------
    subpackages : sequence of str, optional
        Subpackages of flexarm (``"physics"``, ...) or modules at its top level
        (``"__init__.py"``); default the whole package.
    root : path, optional
        The package directory; default the one ``flexarm`` was imported from (so an
        installed package hashes its installed sources).

    Returns
    -------
    str
        Hash of every ``*.py`` file below them, in the order of their paths relative to
        the package, each path hashed with its content (a moved module changes it).

    Raises
    ------
    ValueError
        When a subpackage or module does not exist.
    """
    root = Path(flexarm.__file__).parent if root is None else Path(root)
    files = set()
    for name in ["."] if subpackages is None else subpackages:
        path = root / name
        if path.suffix == ".py" and path.is_file():
            files.add(path.relative_to(root).as_posix())
        elif (path / "__init__.py").is_file():
            files |= {p.relative_to(root).as_posix() for p in path.rglob("*.py")}
        else:
            raise ValueError(f"{name!r} is not a subpackage or module of flexarm ({root})")
    files = sorted(files)
    h = hashlib.sha256()
    for rel in files:
        h.update(f"{rel}\n".encode())
        h.update((root / rel).read_bytes())
    return h.hexdigest()[:16]
