"""Diff this run's snapshot against the accepted reference, for the report (Snakemake script).

The diff is :func:`flexarm.regression.cli.run_diff`, the one `flexarm diff` and
`snakemake diff` run, so the report's PASS/FAIL is theirs: a damaged or edited reference
file (exit status 2) is a FAIL here too.  The result is written whatever it is; the
commands are the ones that fail on a change.
At most ``diff_max_cells`` moved cells are listed; every dataset is summarised.
"""

import html
import json
from pathlib import Path

from flexarm.regression.cli import run_diff
from flexarm.regression.files import atomic_write
from flexarm.regression.render import diff_to_html_fragment
from flexarm.regression.snapshot import MANIFEST
from flexarm.studies.workflow import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    sm = snakemake  # noqa: F821
    reference = sm.params.reference
    outcome = run_diff(reference, sm.input.snapshot, max_cells=sm.params.max_cells)
    data = {"reference": reference, **outcome.to_dict()}
    if not Path(reference, MANIFEST).exists():
        data["reference"] = None
        data["summary"] = (f"no reference snapshot ({reference}/{MANIFEST} missing): nothing "
                           f"to compare with; `flexarm diff` exits 2")
        fragment = (f"<p class=\"diff-summary diff-fail\">No reference snapshot is committed "
                    f"({html.escape(reference)}/ holds no {MANIFEST}).</p>\n")
    elif outcome.result is not None:
        fragment = diff_to_html_fragment(outcome.result)
    else:
        fragment = (
            f'<p class="diff-summary diff-fail">{html.escape(outcome.summary)}</p>\n'
            f"<p>This is what <code>flexarm diff {html.escape(reference)} "
            f"{html.escape(str(sm.input.snapshot))}</code> and <code>snakemake diff</code> "
            f"report (exit status 2). If a file of the reference was edited or damaged, "
            f"restore it (<code>git checkout -- {html.escape(reference)}</code>); if this "
            f"run's results are the ones to keep, accept them (<code>flexarm accept</code>)."
            f"</p>\n"
        )
    log(data["summary"])
    atomic_write(sm.output.json, json.dumps(data, indent=2, sort_keys=True) + "\n")
    atomic_write(sm.output.fragment, fragment)
