"""The report's figures as plotly figure dicts (data + layout), built from
:class:`~vibiso.report.data.ReportData` with no recomputation: curves are the
engine's arrays, put in dB where the axis says so."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..model.labels import DOF_NAMES, LOAD_NAMES
from .data import DETAIL_DOF, STRUTS, ReportData
from .groups import ROWS, body_groups, group_sums, isolator_groups, largest_rows, type_groups
from .section import FONT, text

__all__ = ["db", "text", "mode_labels", "view3d_geometry", "mode_bars", "energy_heatmap",
           "strain_heatmap", "transmitted_figure", "frf_figure", "box_size", "shape_rows"]

Figure = dict[str, Any]
#: ``meta.x`` of a trace drawn on the report's frequency grid: the page gives it that
#: grid as its ``x`` (held once in the page, not once per curve).
GRID = "grid"
#: Curves below this fraction of their panel's peak everywhere are roundoff of a zero.
ZERO_SHARE = 1e-9


def _texts(labels) -> list[str]:
    return [text(label) for label in labels]


def db(values: NDArray[np.float64]) -> list[float | None]:
    """``20 log10(values)`` as a list, with ``None`` (a gap) where it is not finite."""
    with np.errstate(divide="ignore"):
        out = 20 * np.log10(np.asarray(values, dtype=float))
    return [float(v) if np.isfinite(v) else None for v in out]


def mode_labels(data: ReportData) -> list[str]:
    return [f"{k + 1}: {f:.2f} Hz" for k, f in enumerate(data.modes.frequencies_hz)]


def box_size(mass: float, inertia: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """Edge lengths and axes of the uniform box with this mass and inertia.

    ``I_1 = m (b^2 + c^2) / 12`` and its permutations give
    ``a^2 = 6 (I_2 + I_3 - I_1) / m``; the triangle inequality keeps it >= 0.
    """
    principal, axes = np.linalg.eigh(inertia)
    total = principal.sum()
    edges = np.sqrt(np.clip(6 * (total - 2 * principal) / mass, 0.0, None))
    return edges, axes


def _layout(title: str, **extra: Any) -> dict[str, Any]:
    return {"title": {"text": title, "x": 0.01}, "font": FONT,
            "margin": {"l": 60, "r": 20, "t": 50, "b": 50}, **extra}


def view3d_geometry(data: ReportData) -> dict[str, Any]:
    """What the 3D view and its animation need: boxes, isolators, mode motions.

    Names and labels are as given (the page sets them as text); the viewer
    escapes what it hands to plotly with the same rule as :func:`text`.
    """
    system, modes = data.system, data.modes
    bodies, extent_points, sizes = [], [], []
    for body in system.bodies:
        edges, axes = box_size(body.mass, body.inertia)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        vertices = body.cog + (signs * edges / 2) @ axes.T
        extent_points.append(vertices)
        if body.intermediate_of is None:
            sizes.append(float(edges.max()))
        bodies.append({"name": body.name, "cog": body.cog.tolist(),
                       "vertices": vertices.tolist(),
                       "intermediate": body.intermediate_of is not None})
    points = np.vstack([*extent_points, np.array([iso.point_a for iso in system.isolators]
                                                 or np.zeros((0, 3)))])
    extent = float(np.ptp(points, axis=0).max()) or 1.0
    # struts at least an eighth of a typical body long (not of the whole model: a long
    # raft's mounts would reach far below it)
    strut = 0.12 * min(extent, float(np.median(sizes)) if sizes else extent)
    index = system.body_index
    isolators = []
    shown = system.isolators
    if len(shown) > STRUTS:  # evenly through the model's order
        shown = tuple(shown[n] for n in np.linspace(0, len(shown) - 1, STRUTS).round()
                      .astype(int))
    for iso in shown:
        p = iso.axes[:, 0]
        gap = float(np.linalg.norm(iso.point_a - iso.point_b))
        half = max(gap, strut) / 2
        middle = (iso.point_a + iso.point_b) / 2
        isolators.append({
            "name": iso.name,
            "top": {"body": index[iso.body_a],
                    "point": _rounded(middle + half * p, 1e-5 * extent)},
            "bottom": {"body": index.get(iso.body_b),
                       "point": _rounded(middle - half * p, 1e-5 * extent)},
        })
    motions = []
    intermediate = [b.intermediate_of is not None for b in system.bodies]
    vertices = np.array(extent_points)                                  # (nbodies, 8, 3)
    arms = vertices - np.array([b.cog for b in system.bodies])[:, None]
    for k in range(len(modes)):
        motion = modes.shapes[:, k].reshape(len(system.bodies), 6)
        moved = motion[:, None, :3] + np.cross(motion[:, None, 3:], arms)
        largest = float(np.linalg.norm(moved, axis=2).max())
        # The drawn excursion (a tenth of the model's size at the largest point), rounded
        # to 1e-4 of the model's size: the animation needs no more, and the page stays small.
        scale = 0.1 * extent / largest if largest > 0 else 0.0
        drawn = _rounded(motion * scale, 1e-4 * extent)
        motions.append([row[:3] if inner else row for row, inner in zip(drawn, intermediate)])
    return {"bodies": bodies, "isolators": isolators, "motions": motions,
            "labels": [f"{label}: {text}" for label, text in
                       zip(mode_labels(data), modes.descriptions)]}


def _rounded(values: NDArray[np.float64], step: float) -> list:
    """``values`` as nested lists rounded to a multiple of ``step`` (ints where whole)."""
    digits = max(0, int(-np.floor(np.log10(step))))
    out = np.round(values, digits)
    out[out == 0] = 0.0  # no "-0"
    return out.tolist()


def shape_rows(data: ReportData) -> tuple[list[str], NDArray[np.float64]]:
    """The mode-shape bars' labels and ``(nrows, nmodes)`` values: every DOF of a model of
    at most :data:`~vibiso.report.data.DETAIL_DOF` DOFs; else the ordinary bodies' DOFs and,
    for each group of intermediate masses, the root mean square of each direction."""
    modes, system = data.modes, data.system
    if system.ndof <= DETAIL_DOF:
        return list(modes.dof_labels), modes.shapes
    labels, rows = [], []
    by_body = modes.shapes.reshape(len(system.bodies), 6, -1)
    groups = body_groups(system)
    chosen: Iterable[int] = range(len(groups))
    if len(groups) > ROWS:  # those with the most kinetic energy in a mode shown, in order
        energy = group_sums(modes.body_energy, groups).max(axis=1)
        chosen = np.sort(np.argsort(-energy, kind="stable")[:ROWS])
    for label, members in ((groups.labels[n], groups.members[n]) for n in chosen):
        if len(members) == 1 and system.bodies[members[0]].intermediate_of is None:
            labels += [f"{label}.{d}" for d in DOF_NAMES]
            rows.append(by_body[members[0]])
        else:
            labels += [f"{label} ({len(members)}) {d}" for d in DOF_NAMES]
            rows.append(np.sqrt((by_body[members] ** 2).mean(axis=0)))
    return labels, np.vstack(rows)


def mode_bars(data: ReportData) -> Figure:
    """Eigenvector components per DOF, one mode at a time (the paper's Figures 7, 8)."""
    modes, labels = data.modes, mode_labels(data)
    rows, values = shape_rows(data)
    buttons = [{"label": label, "method": "update",
                "args": [{"y": [values[:, k].tolist()]},
                         {"title.text": text(f"Mode {label}: {modes.descriptions[k]}")}]}
               for k, label in enumerate(labels)]
    return {
        "data": [{"type": "bar", "x": _texts(rows), "y": values[:, 0].tolist(),
                  "marker": {"color": "#3b6ea5"}, "name": "mode shape"}],
        "layout": _layout(text(f"Mode {labels[0]}: {modes.descriptions[0]}"),
                          yaxis={"title": {"text": "mass-normalised component"}},
                          # upright labels end under their own bar (slanted ones, thinned
                          # by plotly when there are many, seemed to name their neighbour)
                          xaxis={"tickangle": -90, "automargin": True,
                                 "tickfont": {"size": 10 if len(rows) > 60 else 12}},
                          updatemenus=[{"buttons": buttons, "x": 1.0, "xanchor": "right",
                                        "y": 1.15, "yanchor": "top"}],
                          height=460),
    }


def energy_heatmap(data: ReportData, by_dof: bool | None = None) -> Figure:
    """Kinetic-energy decoupling matrix: share of each mode's energy per DOF, body or group
    of intermediate masses (whichever gives at most :data:`~vibiso.report.groups.ROWS`
    rows, the finest first)."""
    modes, system = data.modes, data.system
    by_dof = len(modes.dof_labels) <= ROWS if by_dof is None else by_dof
    if by_dof:
        values, rows, what = modes.kinetic_energy, list(modes.dof_labels), "DOF"
    elif len(modes.body_names) <= ROWS:
        values, rows, what = modes.body_energy, list(modes.body_names), "body"
    else:
        groups = body_groups(system)
        values, what = group_sums(modes.body_energy, groups), "body"
        rows = [label if len(m) == 1 else f"{label} ({len(m)} masses)"
                for label, m in zip(groups.labels, groups.members)]
        values, rows = largest_rows(values, rows, "bodies")
    fig = _heatmap(np.clip(values, 0, None), rows, mode_labels(data),
                   f"Kinetic energy by {what} and mode", colour_title="share")
    fig["data"][0].update(zmin=0, zmax=1)
    return fig


def strain_heatmap(data: ReportData) -> Figure:
    """Share of each mode's strain energy in each isolator (or group of isolators), coloured
    relative to the mode's largest share: which mounts work in which mode."""
    system = data.system
    names = [iso.name for iso in system.isolators]
    values = data.strain_energy
    if len(names) > ROWS:
        groups = isolator_groups(system)
        if len(groups) > ROWS:  # many pairs of bodies: by mount type, if that is fewer
            groups = min(groups, type_groups(system), key=len)
        values = group_sums(values, groups)
        names = [f"{label} ({len(m)})" for label, m in zip(groups.labels, groups.members)]
        values, names = largest_rows(values, names, "groups of isolators")
    peak = values.max(axis=0, initial=0.0)
    relative = np.divide(values, peak, out=np.zeros_like(values), where=peak > 0)
    fig = _heatmap(relative, names, mode_labels(data),
                   "Strain energy by isolator and mode (colour: share relative to the "
                   "mode's largest)", colour_title="of largest")
    fig["data"][0].update(zmin=0, zmax=1, customdata=values.tolist(),
                          hovertemplate="%{y} in mode %{x}: %{customdata:.3f} of the "
                                        "mode's strain energy<extra></extra>")
    return fig


def _heatmap(values: NDArray[np.float64], rows: list[str], columns: list[str],
             title: str, colour_title: str) -> Figure:
    return {
        "data": [{"type": "heatmap", "z": values.tolist(),
                  "x": _texts(columns), "y": _texts(rows),
                  "colorscale": [[0.0, "#ffffff"], [0.25, "#c6dbef"], [1.0, "#08306b"]],
                  "colorbar": {"title": {"text": colour_title}},
                  "hovertemplate": "%{y} in mode %{x}: %{z:.3f}<extra></extra>"}],
        "layout": _layout(title, height=max(360, 16 * len(rows) + 200),
                          xaxis={"tickangle": -90, "automargin": True},
                          yaxis={"autorange": "reversed", "automargin": True}),
    }


def _forcing_lines(data: ReportData, axis: str) -> list[dict[str, Any]]:
    return [{"type": "line", "xref": axis, "yref": f"{axis.replace('x', 'y')} domain",
             "x0": c.forcing.frequency_hz, "x1": c.forcing.frequency_hz, "y0": 0, "y1": 1,
             "line": {"dash": "dash", "color": "#c0392b", "width": 1}}
            for c in data.forcing]


def transmitted_figure(data: ReportData, body: str) -> Figure:
    """Summed magnitude of each ground-force component for the body's six unit loads.

    One panel per load; the Fz curve of the Fz load and of the Mx load are the
    paper's Figures 9 and 10.  A component that stays below :data:`ZERO_SHARE`
    of its panel's largest value is zero by symmetry and is not drawn.
    """
    traces, layout = [], _layout(f"Force on the foundation per unit load on {text(body)} "
                                 "(sum over grounded isolators of |F|, dB re 1 N per N "
                                 "or per N m)", height=640, showlegend=True)
    colours = {"Fx": "#1f77b4", "Fy": "#2ca02c", "Fz": "#d62728"}
    annotations, shapes = [], []
    shown: set[str] = set()
    for n, load in enumerate(LOAD_NAMES):
        result = data.transmitted[f"{body}.{load}"]
        row, col = divmod(n, 3)
        suffix = "" if n == 0 else str(n + 1)
        x0, y0 = col / 3 + 0.04, (1 - row) * 0.53
        # the frequency title under the lower row only: under the upper row it ran into
        # the lower panels' titles
        layout[f"xaxis{suffix}"] = {"type": "log", "domain": [x0, x0 + 0.27],
                                    "anchor": f"y{suffix}",
                                    "title": {"text": "frequency (Hz)" if row else ""}}
        layout[f"yaxis{suffix}"] = {"domain": [y0, y0 + 0.4], "anchor": f"x{suffix}",
                                    "title": {"text": "dB"}}
        annotations.append({"text": f"unit {load}", "xref": f"x{suffix} domain",
                            "yref": f"y{suffix} domain", "x": 0.5, "y": 1.08,
                            "showarrow": False})
        shapes += _forcing_lines(data, f"x{suffix}")
        curves = {c: result.summed_magnitude[:, n] for n, c in enumerate(("Fx", "Fy", "Fz"))}
        peak = max(curve.max() for curve in curves.values())
        for component, curve in curves.items():
            if curve.max() <= ZERO_SHARE * peak:
                continue  # zero by symmetry: what is left is roundoff
            traces.append({
                "type": "scatter", "mode": "lines", "y": db(curve), "name": f"sum |{component}|",
                "legendgroup": component, "showlegend": component not in shown,
                "line": {"color": colours[component], "width": 1.5},
                "xaxis": f"x{suffix}", "yaxis": f"y{suffix}",
                "meta": {"input": f"{body}.{load}", "component": component, "x": GRID}})
            shown.add(component)
    layout["annotations"], layout["shapes"] = annotations, shapes
    return {"data": traces, "layout": layout}


def frf_figure(data: ReportData, body: str) -> Figure:
    """The body's six driving-point receptances in dB."""
    result = data.frf
    assert result is not None  # there is one for every body of data.response_bodies
    traces = []
    for dof, load in zip(DOF_NAMES, LOAD_NAMES):
        output, input = f"{body}.{dof}", f"{body}.{load}"
        traces.append({"type": "scatter", "mode": "lines",
                       "y": db(np.abs(result.select(output, input))),
                       "name": text(f"{output} / {input}"),
                       "meta": {"output": output, "input": input, "x": GRID}})
    return {"data": traces, "layout": _layout(
        f"Driving-point receptance of {text(body)} (dB re 1 m/N, or rad/(N m) for rotations)",
        height=420, xaxis={"type": "log", "title": {"text": "frequency (Hz)"}},
        yaxis={"title": {"text": "dB"}}, shapes=_forcing_lines(data, "x"))}
