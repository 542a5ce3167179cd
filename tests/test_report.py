"""Report context: long grids are sampled in the tables, printed rows always shown."""

from flexarm.studies.io import solve_study
from flexarm.view.mathtext import symbol_html
from flexarm.view.report import (
    _shown_rows,
    provenance,
    snapshot_files,
    study_context,
    trace_links,
)


def test_shown_rows_keeps_compared_rows_and_ends():
    assert _shown_rows(10, [3], 60) == list(range(10))
    rows = _shown_rows(1000, [7, 501], 20)
    assert rows[0] == 0 and rows[-1] == 999 and 7 in rows and 501 in rows
    assert len(rows) <= 22 and rows == sorted(set(rows))


def test_long_study_table_is_sampled(tmp_path):
    cfg = {"vary": ["alpha_m2"], "values": {"start": 0, "stop": 20, "num": 200}, "title": "T",
           "caption": "", "fixed": {}, "published": ""}
    ds = solve_study(cfg, models=["published"], n_modes=2)
    ctx = study_context("t", cfg, ds, max_rows=25)
    assert ctx["npoints"] == 200 and ctx["nshown"] == len(ctx["groups"]) <= 25
    assert ctx["groups"][0]["value"] == "0" and ctx["groups"][-1]["value"] == "20"


def test_map_study_table_is_sampled_over_its_points():
    cfg = {"axes": {"chi": [0.5, 1, 2], "alpha_m2": {"start": 0, "stop": 10, "num": 11}},
           "title": "M", "caption": "", "fixed": {"alpha_M": 1.0}, "published": ""}
    ds = solve_study(cfg, models=["published"], n_modes=2)
    ctx = study_context("m", cfg, ds, max_rows=5)
    assert ctx["npoints"] == 33 and ctx["maps"] and ctx["shape"] == "3 × 11"
    chi, alpha_m2 = symbol_html("chi"), symbol_html("alpha_m2")
    assert ctx["groups"][0]["value"] == f"{chi} = 0.5, {alpha_m2} = 0"
    assert ctx["groups"][-1]["value"] == f"{chi} = 2, {alpha_m2} = 10"
    assert ctx["varies"] == f"{chi} × {alpha_m2}"


def test_provenance_names_date_host_platform_python():
    import datetime

    now = datetime.datetime(2026, 1, 2, 3, 4, 5, tzinfo=datetime.UTC)
    p = provenance("abc", commit="0123", now=now)
    assert p["date"] == "2026-01-02 03:04:05 UTC"
    assert p["host"] and p["platform"] and p["python"].split()[0].count(".") == 2
    assert p["commit"] == "0123" and p["config_hash"] == "abc"


def test_trace_links_local_and_at_a_commit():
    items = [{"path": "results/figures/x.nc", "snapshot": "results/snapshot/figure.x.csv",
              "rule": "make_x", "rule_file": "workflow/rules/figures.smk", "rule_line": 12,
              "script": "workflow/scripts/make_x.py"}]
    local = trace_links(items, report_dir="results/report", commit="abc")
    assert [link["href"] for link in local] == ["../figures/x.nc", "../snapshot/figure.x.csv",
                                                "../../workflow/rules/figures.smk",
                                                "../../workflow/scripts/make_x.py"]
    assert [link["kind"] for link in local] == ["data", "snapshot", "rule", "script"]
    remote = trace_links(items, report_dir="results/report", commit="abc+dirty",
                         repository_url="https://example.org/flexarm/")
    assert remote[2]["href"] == "https://example.org/flexarm/blob/abc/workflow/rules/figures.smk#L12"
    assert remote[0]["href"] == "../figures/x.nc"              # data stays local
    # the same file twice is linked once
    assert len(trace_links(items * 2, report_dir="results/report", commit="abc")) == 4
    # run outside the repository: the code is named, not linked (no path that depends on
    # where the repository is)
    away = trace_links([dict(items[0], code_is_local=False)], report_dir="results/report",
                       commit="abc")
    assert [(link["kind"], link["href"]) for link in away][2:] == [("rule", ""), ("script", "")]


def test_snapshot_links_name_the_file_the_snapshot_holds():
    items = [{"path": "results/studies/map.nc", "snapshot": "results/snapshot/study.map.csv"},
             {"path": "results/studies/t.nc", "snapshot": "results/snapshot/study.t.csv"},
             {"path": None, "snapshot": None, "rule": "report"}]
    datasets = {"study.map": {"file": "study.map.nc", "representation": "netcdf",
                              "summary": "study.map.summary.csv"},
                "study.t": {"file": "study.t.csv", "representation": "text"}}
    out = snapshot_files(items, datasets)
    assert [i["snapshot"] for i in out] == ["results/snapshot/study.map.summary.csv",
                                            "results/snapshot/study.t.csv", None]
    assert items[0]["snapshot"] == "results/snapshot/study.map.csv"  # the input is kept
    assert snapshot_files(items, {}) == items
