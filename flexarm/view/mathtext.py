"""Mathematical notation for the figures (matplotlib mathtext) and the report (HTML).

One table of symbols, :data:`TEX`, names every quantity the report shows; figures use
it as mathtext (``$\\alpha_{m2}$``), the HTML report renders the same TeX with
:func:`math_html`, a small TeX subset (Greek letters, sub- and superscripts, ``\\bar``,
``\\frac`` as a stacked fraction, ``\\sqrt``, relations and a few operators) to HTML
with ``<sub>``/``<sup>`` and the classes ``math`` and ``frac`` of the report's style sheet.
It needs no network resource and no JavaScript, so the report stays self-contained.

Text written for the report (config notes, captions, the errata) marks its mathematics
with ``$...$``; everything outside is escaped as plain text.
"""

from __future__ import annotations

import html
import re

__all__ = ["TEX", "label", "math_html", "rst", "symbol_html", "tex", "text_html"]

#: TeX of every named quantity (parameters of eq. 12, coefficients, damping, amplitude).
TEX = {
    "alpha_m1": r"\alpha_{m1}",
    "alpha_m2": r"\alpha_{m2}",
    "alpha_M": r"\alpha_M",
    "alpha_L": r"\alpha_L",
    "chi": r"\chi",
    "alpha1": r"\alpha_1",
    "alpha2": r"\alpha_2",
    "alpha3": r"\alpha_3",
    "mu2": r"\mu_2",
    "a0": r"a_0",
    "beta_bar": r"\bar{\beta}",
    "sigma": r"\sigma",
    "Omega1": r"\Omega_1",
    "Omega2": r"\Omega_2",
    "Gamma": r"\Gamma",
    "k": r"k",
    "b": r"b",
}

_GREEK = {
    "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "epsilon": "ε", "varepsilon": "ε",
    "zeta": "ζ", "eta": "η", "theta": "θ", "kappa": "κ", "lambda": "λ", "mu": "μ", "nu": "ν",
    "xi": "ξ", "pi": "π", "rho": "ρ", "sigma": "σ", "tau": "τ", "phi": "φ", "varphi": "φ",
    "chi": "χ", "psi": "ψ", "omega": "ω", "Gamma": "Γ", "Delta": "Δ", "Theta": "Θ",
    "Lambda": "Λ", "Xi": "Ξ", "Pi": "Π", "Sigma": "Σ", "Phi": "Φ", "Psi": "Ψ", "Omega": "Ω",
}
_SYMBOLS = {
    "le": "≤", "leq": "≤", "ge": "≥", "geq": "≥", "ne": "≠", "neq": "≠", "approx": "≈",
    "pm": "±", "mp": "∓", "times": "×", "cdot": "·", "to": "→", "rightarrow": "→",
    "infty": "∞", "partial": "∂", "int": "∫", "sum": "∑", "ldots": "…", "dots": "…",
    "cdots": "⋯", "propto": "∝", "sim": "∼", "quad": "\u2003", "qquad": "\u2003\u2003",
    ",": "\u2009", ";": "\u2005", "!": "", " ": " ", "prime": "′", "%": "%", "{": "{",
    "}": "}", "in": "∈", "circ": "°", "sin": "sin", "cos": "cos", "sinh": "sinh",
    "cosh": "cosh", "exp": "exp", "ln": "ln", "log": "log", "max": "max", "min": "min",
    "det": "det", "sgn": "sgn",
}
_DROP = {"left", "right", "big", "Big", "displaystyle", "textstyle"}


def tex(name):
    """Mathtext ``$...$`` of a named quantity (:data:`TEX`); unknown names as given."""
    return f"${TEX[name]}$" if name in TEX else str(name)


def label(names, unit="-"):
    """Axis label of parameters set together, e.g. ``$\\alpha_{m1} = \\alpha_{m2}$ [-]``."""
    body = " = ".join(TEX.get(n, n) for n in names)
    return f"${body}$" + (f" [{unit}]" if unit else "")


def _group(s, i):
    """The argument starting at s[i]: a {...} group or one token; returns (text, next)."""
    while i < len(s) and s[i] == " ":
        i += 1
    if i >= len(s):
        return "", i
    if s[i] == "{":
        depth, j = 1, i + 1
        while j < len(s) and depth:
            depth += {"{": 1, "}": -1}.get(s[j], 0)
            j += 1
        return s[i + 1 : j - 1], j
    if s[i] == "\\":
        m = re.match(r"\\([A-Za-z]+|.)", s[i:])
        return m.group(0), i + len(m.group(0))
    return s[i], i + 1


def _render(s):
    """TeX subset -> HTML (escaped)."""
    out, i = [], 0
    while i < len(s):
        c = s[i]
        if c == "\\":
            m = re.match(r"\\([A-Za-z]+|.)", s[i:])
            name = m.group(1)
            i += len(m.group(0))
            if name in _GREEK:
                out.append(_GREEK[name])
            elif name in _SYMBOLS:
                out.append(html.escape(_SYMBOLS[name]))
            elif name in _DROP:
                pass
            elif name in ("bar", "overline", "hat", "tilde", "dot", "ddot"):
                arg, i = _group(s, i)
                mark = {"bar": "\u0304", "overline": "\u0305", "hat": "\u0302",
                        "tilde": "\u0303", "dot": "\u0307", "ddot": "\u0308"}[name]
                inner = _render(arg)
                out.append(inner + mark if len(arg.strip("{}")) == 1 or arg.startswith("\\")
                           and len(inner) == 1 else f'<span class="over">{inner}</span>')
            elif name == "frac":
                num, i = _group(s, i)
                den, i = _group(s, i)
                out.append(f'<span class="frac"><span class="num">{_render(num)}</span>'
                           f'<span class="den">{_render(den)}</span></span>')
            elif name == "sqrt":
                arg, i = _group(s, i)
                out.append(f"√({_render(arg)})" if len(arg) > 1 else f"√{_render(arg)}")
            elif name in ("mathrm", "text", "mathit", "mathbf", "operatorname"):
                arg, i = _group(s, i)
                out.append(html.escape(arg) if name == "text" else _render(arg))
            else:
                raise ValueError(f"math_html: unsupported TeX command \\{name} in {s!r}")
        elif c in "_^":
            arg, i = _group(s, i + 1)
            tag = "sub" if c == "_" else "sup"
            out.append(f"<{tag}>{_render(arg)}</{tag}>")
        elif c in "{}":
            i += 1
        elif c == "-":
            out.append("−")
            i += 1
        elif c == "'":
            out.append("′")
            i += 1
        elif c == "~":
            out.append("\u00a0")
            i += 1
        else:
            out.append(html.escape(c))
            i += 1
    return "".join(out)


def math_html(tex_text):
    """One TeX formula (without ``$``) as HTML: ``<span class="math">...</span>``."""
    return f'<span class="math">{_render(tex_text)}</span>'


def text_html(text):
    """Text with ``$...$`` mathematics as HTML; the rest escaped (``\\$`` is a dollar)."""
    if text is None:
        return ""
    text = str(text)
    parts = re.split(r"(?<!\\)\$", text)
    if len(parts) % 2 == 0:
        raise ValueError(f"unbalanced $ in {text!r}")
    out = []
    for k, part in enumerate(parts):
        if k % 2:
            out.append(math_html(part))
        else:
            out.append(html.escape(part.replace("\\$", "$"), quote=False))
    return "".join(out)


def symbol_html(name):
    """HTML of a named quantity (:data:`TEX`), e.g. ``alpha_m2`` -> α<sub>m2</sub>."""
    return math_html(TEX[name]) if name in TEX else html.escape(str(name))


def rst(text):
    """Text with ``$...$`` mathematics as reStructuredText (``:math:`...```), for the
    captions of Snakemake's report (``snakemake --report``)."""
    if text is None:
        return ""
    parts = re.split(r"(?<!\\)\$", str(text))
    if len(parts) % 2 == 0:
        raise ValueError(f"unbalanced $ in {text!r}")
    return "".join(f":math:`{p}`" if k % 2 else p.replace("\\$", "$").replace("`", "'")
                   for k, p in enumerate(parts))
