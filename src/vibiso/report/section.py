"""A section that an analysis adds to the report, rendered by its own template fragment.

An analysis beyond the built-in ones (a shock check, a design study, a base-motion
case) adds its section as one module in ``report/`` with a function
``section(system: System, plan: Plan) -> Section | None`` (None when the model file defines
nothing for it), listed in :data:`vibiso.report.data.SECTIONS`. The function computes
through the public API, renders its body with :func:`fragment` from a template
``<name>.html.j2`` beside it, and returns its figures as plotly figure dicts
(``{"data": [...], "layout": {...}}``, as in ``report/figures.py``; JSON values only)
keyed by the ids of the ``<div class="figure">`` elements in that body.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib.resources import files
from typing import Any

__all__ = ["Section", "fragment", "text", "FONT"]

#: The font of every figure on the page.
FONT = {"family": "system-ui, -apple-system, Segoe UI, Roboto, sans-serif", "size": 12}


@dataclass(frozen=True)
class Section:
    """One section of the report.

    Attributes
    ----------
    id : str
        The HTML anchor, also the prefix of its figures' ids.
    title : str
        The heading and the link text in the page's navigation.
    html : str
        The section's body: trusted HTML, as rendered by :func:`fragment`.
    figures : dict of str to dict
        The plotly figures (``{"data": [...], "layout": {...}}``) to draw, keyed by
        the id of their ``<div>`` in ``html``.
    """

    id: str
    title: str
    html: str
    figures: dict[str, Any] = field(default_factory=dict)


def fragment(template: str, **context: Any) -> str:
    """Render the template file ``template`` of this package (autoescaped) with ``context``."""
    import jinja2

    env = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True)
    text = (files(__package__) / template).read_text(encoding="utf-8")
    return env.from_string(text).render(**context)


def text(label: str) -> str:
    """A name or label as plotly shows it: literally, never as markup.

    Plotly renders a subset of HTML in titles, tick labels, legends and hover
    text (``<a href>``, ``<b>``, ``<br>``); with ``&``, ``<`` and ``>`` as
    entities a name such as ``<a href=x>`` is drawn as those characters.
    Every section's figures use this one rule.
    """
    return label.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
