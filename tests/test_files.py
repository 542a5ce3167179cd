"""Outputs are replaced whole (temporary file in the target's folder, then a rename): a failed
write leaves the old file and no temporary file; a new file is readable by the group."""

import json
import os
import stat

import numpy as np
import pytest
import xarray as xr

from flexarm.regression.files import FILE_MODE, atomic_write, replacing
from flexarm.studies.io import read_sweep_state, write_netcdf, write_sweep_state


def _mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


def test_atomic_write_text_and_bytes(tmp_path):
    target = tmp_path / "sub" / "a.json"
    assert atomic_write(target, '{"x": 1}\n') == target
    assert json.loads(target.read_text()) == {"x": 1}
    atomic_write(target, b"\x00\x01")
    assert target.read_bytes() == b"\x00\x01"
    assert sorted(p.name for p in target.parent.iterdir()) == ["a.json"]


def test_new_files_get_the_umask_mode_not_mkstemps_0600(tmp_path):
    (tmp_path / "plain.txt").write_text("x")  # what open(..., "w") gives
    assert FILE_MODE == _mode(tmp_path / "plain.txt")
    atomic_write(tmp_path / "a.txt", "x")
    write_netcdf(xr.Dataset({"v": ("x", np.arange(3.0))}), tmp_path / "a.nc")
    write_sweep_state({"tau": 0.0, "y": [0.1, 0.2, 0.3, 0.4]}, tmp_path / "s.json")
    for name in ("a.txt", "a.nc", "s.json"):
        assert _mode(tmp_path / name) == FILE_MODE, name


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "report.html"
    target.write_text("old")
    with pytest.raises(RuntimeError, match="disk full"):
        with replacing(target) as tmp:
            assert tmp.parent == target.parent and tmp.name.endswith(".tmp")
            tmp.write_text("half of the n")
            raise RuntimeError("disk full")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["report.html"]


def test_a_failed_netcdf_write_leaves_the_old_file(tmp_path):
    target = tmp_path / "chunk.nc"
    write_netcdf(xr.Dataset({"v": ("x", np.arange(3.0))}), target)
    before = target.read_bytes()
    bad = xr.Dataset({"v": ("x", np.array([object(), object()]))})  # not serialisable
    with pytest.raises(Exception):  # noqa: B017 - whatever netCDF4 raises
        write_netcdf(bad, target)
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["chunk.nc"]


def test_temporary_names_are_unique_per_writer(tmp_path):
    target = tmp_path / "x.csv"
    with replacing(target) as first, replacing(target) as second:
        assert first != second
        first.write_text("1")
        second.write_text("2")
    assert target.read_text() in ("1", "2")
    assert [p.name for p in tmp_path.iterdir()] == ["x.csv"]


def test_sweep_state_round_trip_leaves_no_temporary(tmp_path):
    path = tmp_path / "0000.json"
    write_sweep_state({"tau": 1.5, "y": [0.1, 0.2, 0.3, 0.4], "escaped": False}, path)
    assert read_sweep_state(path)["tau"] == 1.5
    with pytest.raises(ValueError, match="4 finite numbers"):
        write_sweep_state({"tau": 0.0, "y": [0.1, float("nan"), 0.3, 0.4]}, path)
    assert [p.name for p in tmp_path.iterdir()] == ["0000.json"]


def test_svg_and_html_writers_replace_whole(tmp_path, monkeypatch):
    import matplotlib.pyplot as plt

    from flexarm.view.plots import save_svg
    from flexarm.view.report import render

    (tmp_path / "t.html.j2").write_text("<p>{{ x }}</p>\n")
    render({"x": 1}, tmp_path, tmp_path / "out" / "index.html", template="t.html.j2")
    assert (tmp_path / "out" / "index.html").read_text().strip() == "<p>1</p>"

    fig = plt.figure()
    save_svg(fig, tmp_path / "out" / "a.svg")
    assert (tmp_path / "out" / "a.svg").read_text().lstrip().startswith("<?xml")

    fig = plt.figure()

    def broken(path, **kwargs):  # a savefig that dies half-way
        open(path, "w").write("<svg")
        raise OSError("disk full")

    monkeypatch.setattr(fig, "savefig", broken)
    with pytest.raises(OSError, match="disk full"):
        save_svg(fig, tmp_path / "out" / "a.svg")
    assert (tmp_path / "out" / "a.svg").read_text().lstrip().startswith("<?xml")
    assert not plt.fignum_exists(fig.number)  # closed all the same
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.svg", "index.html"]
    for name in ("a.svg", "index.html"):
        assert _mode(tmp_path / "out" / name) == FILE_MODE
