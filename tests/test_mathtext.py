"""Mathematics in the report (HTML from TeX) and in the figures (mathtext)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pytest

from flexarm.physics import static
from flexarm.physics.resonance import TREND_CLAIMS, TREND_MEASURES
from flexarm.studies.shape_trends import SHAPE_CLAIMS
from flexarm.view.mathtext import TEX, label, math_html, tex, text_html


def test_subset_to_html():
    assert math_html(r"\alpha_{m2}") == '<span class="math">α<sub>m2</sub></span>'
    assert math_html(r"e^{i\phi}") == '<span class="math">e<sup>iφ</sup></span>'
    assert math_html(r"a_0 \le 0.023") == '<span class="math">a<sub>0</sub> ≤ 0.023</span>'
    assert math_html(r"\pm 20\,\%") == '<span class="math">± 20\u2009%</span>'
    assert "β̄" in math_html(r"\bar{\beta}_n")
    frac = math_html(r"\frac{\rho_1 A_1 g}{24 E_1 I_1}")
    assert '<span class="num">ρ<sub>1</sub> A<sub>1</sub> g</span>' in frac
    assert '<span class="den">24 E<sub>1</sub> I<sub>1</sub></span>' in frac


def test_text_outside_math_is_escaped():
    out = text_html("a < b & $x^2$ costs \\$5")
    assert out == 'a &lt; b &amp; <span class="math">x<sup>2</sup></span> costs $5'


def test_errors_name_the_problem():
    with pytest.raises(ValueError, match="unbalanced"):
        text_html("$x")
    with pytest.raises(ValueError, match="unsupported TeX command"):
        math_html(r"\foo x")


def test_every_text_of_the_report_renders():
    # no raw notation left: everything the report shows from the code goes through TeX
    texts = [static.EQ24_PRINTED, *static.EQ24_DERIVED]
    for t in texts:
        math_html(t)
    for t in (*static.EQ24_DIFFERENCES, *TREND_MEASURES.values(),
              *(c["reading"] for c in SHAPE_CLAIMS)):
        text_html(t)
    for _, claims in TREND_CLAIMS.values():
        for c in claims:
            for _, _, lab in c["readings"]:
                text_html(lab)
    assert "x²" not in "".join(math_html(t) for t in static.EQ24_DERIVED)


def test_mathtext_labels_render_in_matplotlib():
    fig, ax = plt.subplots()
    for name in TEX:
        ax.text(0.5, 0.5, tex(name))
    ax.set_xlabel(label(["alpha_m1", "alpha_m2"]))
    fig.canvas.draw()                       # raises on a mathtext error
    plt.close(fig)
    assert label(["chi"]) == r"$\chi$ [-]"


def test_every_text_of_the_paper_config_renders(paper_config):
    # captions, corrections, notes and labels are TeX in $...$; nothing raw stays outside
    import re

    texts = []
    for section in ("studies", "mode_shapes"):
        for item in paper_config[section].values():
            texts += [item.get(k) for k in ("caption", "correction", "note")]
    for item in paper_config["resonance"]["figures"].values():
        texts += [item.get(k) for k in ("caption", "correction", "note")]
    texts += [paper_config["resonance"]["note"], paper_config["static_deflection"]["caption"]]
    texts += [c["label"] for c in paper_config["static_deflection"]["cases"]]
    raw = re.compile(r"alpha_|\bmu2\b|\bchi\b|e\^\{|\+-|<=|\bsigma\b")
    for t in filter(None, texts):
        html = text_html(t)
        outside = re.sub(r"\$[^$]*\$", "", t)
        assert not raw.search(outside), t
        assert "$" not in html, t
