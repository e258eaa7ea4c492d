"""The page: one self-contained HTML file, its template, style and script in assets/ (inline in
the page, nothing loaded from anywhere), with the data and the palette filled in."""

from __future__ import annotations

import html
import json
import re
from functools import lru_cache
from pathlib import Path
from typing import Optional, Sequence, Union

from ..scenario import ScenarioSource
from .documents import PlanSource
from .panels import page_data

_ASSETS = Path(__file__).resolve().parent / "assets"


@lru_cache(maxsize=1)
def _template() -> str:
    """viewer.html with viewer.css and viewer.js put in its style and script elements."""
    text = (_ASSETS / "viewer.html").read_text(encoding="utf-8")
    parts = {"CSS": (_ASSETS / "viewer.css").read_text(encoding="utf-8"),
             "SCRIPT": (_ASSETS / "viewer.js").read_text(encoding="utf-8")}
    return re.sub(r"\{\{(CSS|SCRIPT)\}\}", lambda m: parts[m.group(1)], text)


def _script_json(data: dict) -> str:
    # Inside <script>, "</script>" or "<!--" in a name would end or confuse the element: escape '<'.
    return json.dumps(data, allow_nan=False, separators=(",", ":")).replace("<", "\\u003c")


def plan_html(scenario: ScenarioSource, plans: Union[PlanSource, Sequence[PlanSource]], *,
              labels: Optional[Sequence[str]] = None, title: Optional[str] = None) -> str:
    """The viewer page as text (see the module docstring)."""
    from ..plotting import PALETTE

    data = page_data(scenario, plans, labels)
    name = data["scene"]["name"] or "plan"
    title = title or f"hgaplan: {name}"
    values = {
        "TITLE": html.escape(title),
        "CSS_VARS": "".join(f"--{k.replace('_', '-')}:{v};" for k, v in PALETTE.items()),
        "PALETTE": json.dumps(PALETTE),
        "DATA": _script_json(data),
    }
    # One pass, so that a value (a name in the data, the title) is never scanned for a placeholder.
    return re.sub(r"\{\{(TITLE|CSS_VARS|PALETTE|DATA)\}\}", lambda m: values[m.group(1)], _template())


def save_plan_html(scenario: ScenarioSource, plans: Union[PlanSource, Sequence[PlanSource]], path, *,
                   labels: Optional[Sequence[str]] = None, title: Optional[str] = None) -> Path:
    """Writes plan_html(...) to ``path`` (UTF-8); returns the path."""
    path = Path(path)
    text = plan_html(scenario, plans, labels=labels, title=title)
    path.write_text(text, encoding="utf-8")
    return path


__all__ = ["plan_html", "save_plan_html"]
