"""Study files: parameter-indexed layout, streaming merge, compression, CF attributes."""

import json

import numpy as np
import pytest
import xarray as xr

from flexarm.physics import eigen
from flexarm.regression.diff import diff_snapshots
from flexarm.regression.snapshot import read_manifest, read_snapshot, write_snapshot
from flexarm.studies.grid import chunk_bounds, grid_of
from flexarm.studies.io import (
    DamagedFileError,
    chunk_dataset,
    merge_study,
    open_dataset,
    solve_study,
    write_netcdf,
)

MAP = {"axes": {"chi": [0.5, 1.0, 2.0], "alpha_m2": {"start": 0, "stop": 10, "num": 5}},
       "fixed": {"alpha_M": 1.5}}


def chunks_of(study, tmp_path, models=("published",), per=4, n_modes=3):
    grid = grid_of(study)
    out = {}
    for model in models:
        for i, (a, b) in enumerate(chunk_bounds(grid.size, per)):
            path = tmp_path / f"{model}-{i:04d}.nc"
            write_netcdf(chunk_dataset(grid, a, b, model=model, n_modes=n_modes), path)
            out.setdefault(model, []).append(path)
    return grid, out


def test_map_is_indexed_by_its_parameters_as_written(tmp_path):
    grid, chunks = chunks_of(MAP, tmp_path, models=("published", "continuum"))
    merge_study(chunks, grid, tmp_path / "map.nc", study="map", title="A map")
    ds = xr.open_dataset(tmp_path / "map.nc")
    assert ds.beta_bar.dims == ("model", "chi", "alpha_m2", "mode")
    assert ds.alpha_m2.values.tolist() == [0, 2.5, 5, 7.5, 10]
    assert float(ds.alpha_M) == 1.5 and float(ds.alpha_L) == 1.0   # fixed: scalar coordinates
    point = ds.sel(chi=2.0, alpha_m2=5.0, model="continuum").beta_bar.values
    np.testing.assert_allclose(point, eigen.eigenvalues(chi=2.0, alpha_m2=5.0, alpha_M=1.5,
                                                        model="continuum", n_modes=3),
                               rtol=0, atol=0)
    assert np.isnan(ds.B2.sel(model="continuum")).all()
    assert ds.beta_bar.sel(mode=1, model="published").plot() is not None
    for key in ("Conventions", "title", "history", "source", "references"):
        assert ds.attrs[key]
    assert ds.attrs["Conventions"].startswith("CF-") and "continuum" in ds.attrs["source"]
    enc = ds.beta_bar.encoding
    assert enc["zlib"] and enc["shuffle"] and enc["chunksizes"] == (1, 3, 5, 3)


def test_merge_is_chunking_independent_and_reproducible(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    grid, a = chunks_of(MAP, tmp_path / "a", per=4)
    _, b = chunks_of(MAP, tmp_path / "b", per=15)
    merge_study(a, grid, tmp_path / "a.nc", study="m")
    merge_study(b, grid, tmp_path / "b.nc", study="m")
    merge_study({"published": list(reversed(a["published"]))}, grid, tmp_path / "c.nc", study="m")
    xa, xb = xr.open_dataset(tmp_path / "a.nc"), xr.open_dataset(tmp_path / "b.nc")
    xr.testing.assert_identical(xa.drop_attrs(), xb.drop_attrs())
    assert (tmp_path / "a.nc").read_bytes() == (tmp_path / "c.nc").read_bytes()


def test_merge_refuses_missing_or_repeated_points(tmp_path):
    grid, chunks = chunks_of(MAP, tmp_path, per=4)
    with pytest.raises(ValueError, match="do not cover point 4"):
        merge_study({"published": [chunks["published"][0]] + chunks["published"][2:]}, grid,
                    tmp_path / "x.nc", study="m")
    with pytest.raises(ValueError, match="given twice"):
        merge_study({"published": chunks["published"] + chunks["published"][:1]}, grid,
                    tmp_path / "x.nc", study="m")
    other = grid_of({**MAP, "fixed": {"alpha_M": 2.0}})
    with pytest.raises(ValueError, match="another grid"):
        merge_study(chunks, other, tmp_path / "x.nc", study="m")
    assert not (tmp_path / "x.nc").exists() and not list(tmp_path.glob(".x.nc*"))


def test_the_reader_is_lazy_and_names_a_damaged_block_when_it_is_read(tmp_path):
    big = {"axes": {"chi": {"start": 0.5, "stop": 2, "num": 40},
                    "alpha_m2": {"start": 0, "stop": 10, "num": 40}}}
    grid, chunks = chunks_of(big, tmp_path, per=800, n_modes=6)
    path = tmp_path / "study.nc"
    merge_study(chunks, grid, path, study="big")
    with open_dataset(path) as ds:  # lazy: nothing but the index coordinates is in memory
        assert not ds.beta_bar.variable._in_memory
        expected = ds.beta_bar.sel(chi=2.0, model="published").values
    data = bytearray(path.read_bytes())
    # zero a stretch in the middle of the data (header and metadata intact)
    mid = len(data) // 2
    data[mid:mid + 4096] = bytes(4096)
    path.write_bytes(bytes(data))
    with open_dataset(path) as ds:  # opens: the damage is in a block of data
        assert ds.sizes["chi"] == 40
        with pytest.raises(DamagedFileError, match=r"study\.nc is damaged \(.*\); rebuild it "
                           r"with: snakemake --cores 2 --forcerun .*study\.nc"):
            for name in ("beta_bar", "B2", "C1", "C2", "C3"):
                ds[name].load()
    assert expected.shape == (40, 6) and np.isfinite(expected).all()


def test_joint_study_selects_on_either_parameter():
    ds = solve_study({"vary": ["alpha_m1", "alpha_m2"], "values": [0.1, 0.5, 2]},
                     models=["published"], n_modes=2)
    assert ds.beta_bar.dims == ("model", "alpha_m1", "mode")
    np.testing.assert_array_equal(ds.sel(alpha_m2=0.5).beta_bar.values,
                                  ds.sel(alpha_m1=0.5).beta_bar.values)


def test_readme_xarray_example(tmp_path):
    """The three lines of the README's "Datasets" section, on a small map."""
    grid, chunks = chunks_of({"axes": {"chi": [1.0, 2.0], "alpha_m2": [0.0, 5.0]}}, tmp_path)
    merge_study(chunks, grid, tmp_path / "results" / "studies" / "resonance_map.nc", study="m")
    import os

    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        import matplotlib

        matplotlib.use("Agg")
        ds = xr.open_dataset("results/studies/resonance_map.nc")
        point = ds.beta_bar.sel(model="published", chi=2.0, alpha_m2=5.0)
        ds.beta_bar.sel(model="published", mode=1).plot()
    finally:
        os.chdir(here)
    assert point.sizes == {"mode": 3}


# ------------------------------------------------------------------ snapshots and diff


def study_snapshot(tmp_path, name, values, text_cells=50_000, shift=None):
    ds = solve_study({"vary": ["chi"], "values": values}, models=["published"], n_modes=2)
    if shift is not None:
        ds["beta_bar"].loc[{"chi": shift}] += 1e-6
    cmp = ds.beta_bar.sel(model="published").to_dataset(name="computed")
    out = tmp_path / name
    write_snapshot({"study.s": ds, "table.s": cmp}, out, config_hash="cfg",
                   text_cells=text_cells)
    return out


@pytest.mark.parametrize("text_cells", [50_000, 0])
def test_inserting_a_grid_value_adds_one_point_per_dataset_and_moves_none(tmp_path, text_cells):
    ref = study_snapshot(tmp_path, "ref", [0.5, 1.0, 2.0], text_cells)
    new = study_snapshot(tmp_path, "new", [0.5, 0.75, 1.0, 2.0], text_cells)
    result = diff_snapshots(ref, new)
    assert result.exit_code == 0 and result.ok
    for d in result.datasets:
        assert d.moved == 0 and d.removed == 0 and d.added > 0
        assert d.grid == {"chi": {"added": {"count": 1, "values": [0.75], "range": [0.75, 0.75]},
                                  "removed": {"count": 0, "values": []}}}
    assert diff_snapshots(ref, new, fail_on_added=True).exit_code == 1


def test_large_datasets_are_netcdf_with_a_text_summary(tmp_path):
    a = study_snapshot(tmp_path, "a", [0.5, 1.0, 2.0], text_cells=10)
    b = study_snapshot(tmp_path, "b", [0.5, 1.0, 2.0], text_cells=10)
    names = sorted(p.name for p in a.iterdir())
    assert names == ["manifest.json", "study.s.nc", "study.s.summary.csv", "table.s.nc",
                     "table.s.summary.csv"]
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), n     # same inputs, same bytes
    summary = (a / "study.s.summary.csv").read_text().splitlines()
    assert summary[0] == "name,dims,shape,count,nan,min,max,mean"
    assert any(line.startswith("beta_bar,chi mode model,3x2x1,6,0,") for line in summary)
    entry = read_manifest(a)["datasets"]["study.s"]
    assert entry["representation"] == "netcdf" and entry["cells"] > 10
    assert read_snapshot(a)["study.s"].open().beta_bar.shape == (1, 3, 2)
    moved = study_snapshot(tmp_path, "c", [0.5, 1.0, 2.0], text_cells=10, shift=1.0)
    result = diff_snapshots(a, moved)
    assert result.exit_code == 1
    cells = [c for c in result.moved_cells() if c.dataset == "study.s"]
    assert sorted(c.coords["mode"] for c in cells) == [1, 2]
    assert all(c.coords["chi"] == 1.0 and c.difference == pytest.approx(1e-6) for c in cells)


def test_outputs_stay_bounded_however_many_cells_move(tmp_path):
    values = list(np.round(np.linspace(0.5, 2, 400), 6))
    ref = study_snapshot(tmp_path, "ref", values, text_cells=100)
    ds = solve_study({"vary": ["chi"], "values": values}, models=["published"], n_modes=2)
    ds["beta_bar"] = ds.beta_bar * (1 + 1e-6)
    write_snapshot({"study.s": ds, "table.s": ds.beta_bar.to_dataset(name="computed")},
                   tmp_path / "new", config_hash="new", text_cells=100)
    result = diff_snapshots(ref, tmp_path / "new", max_cells=7)
    study = next(d for d in result.datasets if d.name == "study.s")
    assert study.moved == 800 and len(study.moved_cells) == 7
    assert len(result.moved_cells()) == 7
    biggest = max(abs(c.difference) for c in result.moved_cells())
    assert biggest == pytest.approx(study.max_abs_difference)
    assert study.where_max["variable"] == "beta_bar"
    assert len(json.dumps(result.to_dict())) < 20_000


def test_a_format_change_is_explained_once(tmp_path):
    ref = study_snapshot(tmp_path, "ref", [0.5, 1.0])
    manifest = json.loads((ref / "manifest.json").read_text())
    manifest["format_version"] = 1
    (ref / "manifest.json").write_text(json.dumps(manifest))
    new = study_snapshot(tmp_path, "new", [0.5, 1.0])
    result = diff_snapshots(ref, new)
    (note,) = result.notes
    assert "format version 1" in note and "version 2" in note and "flexarm accept" in note
    assert result.to_dict()["notes"] == [note]
    assert diff_snapshots(new, new).notes == []
