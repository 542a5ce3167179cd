"""Shared fixtures; and the guard that keeps tests off the user's config/config.yaml.

Tests that need the paper's studies use the pinned copy ``tests/data/paper_config.yaml``
(fixture ``paper_config``).  An audit hook makes any attempt of this test process to open
the repository's ``config/config.yaml`` fail, so that a user editing it (as the README
suggests) can never break a test, and a new test cannot start depending on it.
"""

from __future__ import annotations

import copy
import os
import sys
from pathlib import Path

import pytest
import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
#: The paper's studies and figures, pinned for the tests.
PAPER_CONFIG = HERE / "data" / "paper_config.yaml"
#: The user's config, which no test may read.
USER_CONFIG = ROOT / "config" / "config.yaml"


class UserConfigRead(RuntimeError):
    """A test tried to read the user's config/config.yaml."""


def _guard(event, args):
    if event != "open" or not args:
        return
    path = args[0]
    if not isinstance(path, (str, bytes, os.PathLike)):
        return  # a file descriptor
    name = os.fsdecode(path)
    if not name.endswith("config.yaml"):
        return
    if Path(name).resolve() == USER_CONFIG.resolve():
        raise UserConfigRead(
            f"a test opened {USER_CONFIG}: tests must not depend on the user's config; use "
            f"the pinned copy {PAPER_CONFIG.relative_to(ROOT)} (fixture paper_config)"
        )


sys.addaudithook(_guard)


@pytest.fixture(scope="session")
def _paper_config():
    return yaml.safe_load(PAPER_CONFIG.read_text(encoding="utf-8"))


@pytest.fixture()
def paper_config(_paper_config):
    """The paper's studies and figures (a fresh copy of the pinned config, as parsed)."""
    return copy.deepcopy(_paper_config)


@pytest.fixture()
def compiled_solvers():
    """Make the compiled eigenvalue kernels answer every call (``_ENGINE = "auto"`` picks the
    numpy solvers for small batches in a fresh process); tests/test_compiled_solvers.py
    checks the two against each other."""
    from flexarm.physics import continuum, modal

    old = modal._ENGINE[0], continuum._ENGINE[0]
    modal._ENGINE[0] = continuum._ENGINE[0] = "compiled"
    yield
    modal._ENGINE[0], continuum._ENGINE[0] = old
