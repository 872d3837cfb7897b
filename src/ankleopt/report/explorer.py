"""The writer of ``ankleopt explore``: one self-contained HTML page to design by hand.

The page (Bokeh, inline resources: no server, no external URL, works offline from disk) holds
the data of :func:`ankleopt.optimize.explore.explorer_data` and recomputes everything in the
browser when a control changes (:mod:`ankleopt.report.explorer_js`): the actuator force, the
electrical power and the current against the motor's ratings over the cycle, the linkage drawn
to scale with the spring and the regions its attachment points may be dragged in, animated over
the cycle, the energy per stride, peak powers and every rating's margin, and a button that
downloads the design file of what is on screen. It consumes data; it computes no physics in
Python.
"""

from __future__ import annotations

from html import escape
from pathlib import Path
from typing import Any, cast

import numpy as np

from ankleopt.io.atomic import write_text
from ankleopt.report.explorer_js import ON_CHANGE, ON_DOWNLOAD, ON_DRAG, ON_FRAME, ON_PLAY, PROGRAM
from ankleopt.springs import SpringMode

#: The page's file name in an output folder.
EXPLORER_NAME = "explorer.html"

#: A select control's options: (value, label).
Options = list[str | tuple[Any, str]]
_MODE_LABELS: Options = [(m.value, m.value) for m in SpringMode]


def _drawing_range(data: dict[str, Any]) -> tuple[tuple[float, float], tuple[float, float]]:
    """x and y ranges [mm] of the drawing: every joint over the cycle, the regions, a margin."""
    g, a = data["geometry"], data["arrays"]
    th1 = g["theta1"]
    ax, ay = g["L1"] * np.cos(th1), g["L1"] * np.sin(th1)
    bx, by = -g["L2"] * np.cos(a["theta2"]), -g["L2"] * np.sin(a["theta2"])
    px, py = ax + g["L4"] * np.cos(a["theta4"]), ay + g["L4"] * np.sin(a["theta4"])
    xs = -1e3 * np.concatenate([[0.0, ax], bx, px])
    ys = -1e3 * np.concatenate([[0.0, ay], by, py])
    pad = 15.0
    return ((float(xs.min()) - pad, float(xs.max()) + pad),
            (float(ys.min()) - pad, float(ys.max()) + pad))


def explorer_html(data: dict[str, Any], *, title: str = "ankleopt explorer") -> str:
    """The explorer page for :func:`~ankleopt.optimize.explore.explorer_data`'s ``data``.

    Parameters
    ----------
    data : dict
        The embedded data (SI).
    title : str
        The page's title.

    Returns
    -------
    str
        A standalone HTML document (Bokeh inline resources).
    """
    from bokeh.document import Document
    from bokeh.embed import file_html
    from bokeh.layouts import column, row
    from bokeh.models import ColumnDataSource, CustomJS, PointDrawTool, Range1d
    from bokeh.models.annotations import Span
    from bokeh.models.widgets import Button, Div, Select, Slider, Spinner, Toggle
    from bokeh.plotting import figure
    from bokeh.resources import INLINE

    st = data["state"]
    lim = data["limits"]
    mm = 1e3
    pairs: Options = [("none", "no spring"), *[(p, f"links {p}") for p in data["pairs"]]]
    lengths: Options = [("free_length", "free length"),
                        ("preload", "preload at the shortest stroke")]
    motors: Options = [(str(i), str(m["label"])) for i, m in enumerate(data["motors"])]
    widgets: dict[str, Any] = {
        "pair": Select(title="spring between links", value=st["pair"], options=pairs),
        "mode": Select(title="spring kind", value=st["mode"], options=_MODE_LABELS),
        "stiffness": Spinner(title="stiffness k [kN/m]", value=st["stiffness"] / mm,
                             low=lim["stiffness"][0] / mm, high=lim["stiffness"][1] / mm,
                             step=1.0, format="0[.]000"),
        "length_spec": Select(title="rest length given by", value=st["length_spec"],
                              options=lengths),
        "free_length": Spinner(title="free length l0 [mm]", value=st["free_length"] * mm,
                               low=lim["free_length"][0] * mm, high=lim["free_length"][1] * mm,
                               step=0.5, format="0[.]000"),
        "preload": Spinner(title="preload at the shortest stroke [N, + tension]",
                           value=st["preload"], low=-1e5, high=1e5, step=10.0,
                           format="0[.]00"),
        "a_x": Spinner(title="attachment a: x along its link [mm]", value=st["a"][0] * mm,
                       step=0.5, format="0[.]000"),
        "a_y": Spinner(title="attachment a: y across it [mm]", value=st["a"][1] * mm,
                       step=0.5, format="0[.]000"),
        "b_x": Spinner(title="attachment b: x along its link [mm]", value=st["b"][0] * mm,
                       step=0.5, format="0[.]000"),
        "b_y": Spinner(title="attachment b: y across it [mm]", value=st["b"][1] * mm,
                       step=0.5, format="0[.]000"),
        "exponent": Spinner(title="exponent p [-] (nonlinear)", value=st["exponent"],
                            low=lim["exponent"][0], high=lim["exponent"][1], step=0.05,
                            format="0[.]000"),
        "reference_deflection": Spinner(
            title="reference deflection d_ref [mm] (nonlinear)",
            value=st["reference_deflection"] * mm, low=lim["reference_deflection"][0] * mm,
            high=lim["reference_deflection"][1] * mm, step=1.0, format="0[.]000"),
        "engage": Spinner(title="clutch engages at [% of cycle]", value=100 * st["engage"],
                          low=0.0, high=100.0, step=1.0, format="0[.]00"),
        "release": Spinner(title="clutch releases at [% of cycle]", value=100 * st["release"],
                           low=0.0, high=100.0, step=1.0, format="0[.]00"),
        "lead": Spinner(title="screw lead [mm]", value=st["lead"] * mm,
                        low=lim["lead"][0] * mm, high=lim["lead"][1] * mm, step=0.1,
                        format="0[.]000"),
        "ratio": Spinner(title="belt ratio [motor turns per screw turn]", value=st["ratio"],
                         low=lim["ratio"][0], high=lim["ratio"][1], step=0.1, format="0[.]000"),
        "motor": Select(title="motor", value=str(st["motor"]),
                        options=motors),
    }
    for name, widget in widgets.items():
        widget.name = name
        widget.width = 290
        widget.js_on_change("value", CustomJS(args={"name": name}, code=ON_CHANGE))
    frame = Slider(title="gait cycle [%] (drawing)", start=0.0, end=100.0 * data["arrays"][
        "cycle"][-1], value=0.0, step=0.1, width=420, name="frame")
    frame.js_on_change("value", CustomJS(code=ON_FRAME))
    widgets["frame"] = frame
    play = Toggle(label="▶ animate the gait cycle", active=False, width=200, name="play")
    play.js_on_change("active", CustomJS(code=ON_PLAY))
    download = Button(label="Download this design (explorer_design.toml)", button_type="success",
                      width=290, name="download")
    download.js_on_event("button_click", CustomJS(code=ON_DOWNLOAD))

    cycle, base = data["arrays"]["cycle"], data["arrays"]["base_force"]
    zeros = np.zeros_like(base)  # until the page has computed them
    src = {"links": ColumnDataSource({"xs": [], "ys": [], "name": [], "color": [],
                                      "width": []}),
           "joints": ColumnDataSource({"x": [], "y": [], "label": []}),
           "spring": ColumnDataSource({"x": [], "y": []}),
           "regions": ColumnDataSource({"xs": [], "ys": []}),
           "points": ColumnDataSource({"x": [], "y": []}, name="attachments"),
           "curves": ColumnDataSource({"pct": 100.0 * cycle, "force": base, "base_force": base,
                                       **dict.fromkeys(("power", "current", "peak_hi",
                                                        "peak_lo", "cont_hi", "cont_lo"),
                                                       zeros)})}
    src["points"].js_on_change("data", CustomJS(code=ON_DRAG))

    x_range, y_range = _drawing_range(data)
    drawing = figure(title="the linkage to scale: drag the spring's ends", width=460, height=460,
                     x_range=Range1d(start=x_range[0], end=x_range[1]),
                     y_range=Range1d(start=y_range[0], end=y_range[1]), match_aspect=True,
                     tools="pan,wheel_zoom,reset", name="drawing",
                     x_axis_label="x [mm]", y_axis_label="y [mm]")
    drawing.patches("xs", "ys", source=src["regions"], fill_color="#f5d76e", fill_alpha=0.3,
                    line_color="#c9a400", line_dash="dotted")
    drawing.multi_line("xs", "ys", source=src["links"], line_color="color",
                       line_width="width", legend_field="name")
    drawing.scatter("x", "y", source=src["joints"], size=8, color="#222")
    drawing.line("x", "y", source=src["spring"], line_color="#ff7f0e", line_width=4,
                 line_dash="dashed", legend_label="spring")
    handles = drawing.scatter("x", "y", source=src["points"], size=14, color="#ff7f0e",
                              line_color="#000")
    drag = PointDrawTool(renderers=[cast(Any, handles)], add=False, drag=True)
    drawing.add_tools(drag)
    drawing.toolbar.active_tap = drag
    drawing.legend.location = "bottom_left"
    drawing.legend.label_text_font_size = "8pt"

    spans: dict[str, Any] = {"frame": []}

    def curve(title: str, y_label: str, field: str, height: int = 220) -> Any:
        fig = figure(title=title, width=560, height=height, x_range=Range1d(start=0.0, end=100.0),
                     x_axis_label="gait cycle [%]", y_axis_label=y_label,
                     tools="pan,box_zoom,wheel_zoom,reset")
        fig.line("pct", field, source=src["curves"], line_width=2)
        toe_off = Span(location=100 * data["gait"]["toe_off_fraction"], dimension="height",
                       line_color="#888", line_dash="dotted")
        now = Span(location=0.0, dimension="height", line_color="#d62728", line_alpha=0.5)
        fig.add_layout(toe_off)
        fig.add_layout(now)
        spans["frame"].append(now)
        return fig

    force_fig = curve("actuator force (dashed: without the spring)", "force [N]", "force")
    force_fig.line("pct", "base_force", source=src["curves"], line_dash="dashed",
                   line_color="#999")
    power_fig = curve("electrical power", "power [W]", "power")
    current_fig = curve("motor current (red: peak limit, orange: continuous rating)",
                        "current [A]", "current")
    for name, colour in (("peak_hi", "#d62728"), ("peak_lo", "#d62728"),
                         ("cont_hi", "#ff7f0e"), ("cont_lo", "#ff7f0e")):
        current_fig.line("pct", name, source=src["curves"], line_color=colour,
                         line_dash="dashed")

    numbers = Div(text="", width=460, name="numbers")
    exact = Div(text="", visible=False, name="exact")
    gait = data["gait"]
    fixed = data["fixed_springs"]
    intro = Div(width=1340, text=(
        f"<h2 style='margin:0.2em 0'>{escape(title)}</h2><p style='margin:0.2em 0'>"
        f"{gait['load_mode']} mode, gait: {escape(str(gait['source']))} (period "
        f"{gait['period']:.3f} s, "
        f"{gait['samples']} samples, toe-off {100 * gait['toe_off_fraction']:.1f} %: the "
        f"dotted line). The design's geometry and stroke trajectory are fixed; the spring and "
        f"the drive are yours. Every number is exact, computed in this page by the laws of "
        f"ankleopt's engine (the spring's share of the force, the motor law, the ratings and "
        f"the two-node thermal model): they equal <code>ankleopt simulate --design</code> "
        f"of the downloaded file to round-off."
        + (f" The design's other springs ({escape(', '.join(fixed))}) stay as they are."
           if fixed else "") + "</p>"))
    controls = column(widgets["pair"], widgets["mode"], widgets["stiffness"],
                      widgets["length_spec"], widgets["free_length"], widgets["preload"],
                      widgets["a_x"], widgets["a_y"], widgets["b_x"], widgets["b_y"],
                      widgets["exponent"], widgets["reference_deflection"], widgets["engage"],
                      widgets["release"], Div(text="<b>drive</b>"), widgets["lead"],
                      widgets["ratio"], widgets["motor"], download, exact)
    layout = column(intro, row(controls, column(drawing, row(play), frame, numbers),
                               column(force_fig, power_fig, current_fig)))
    doc = Document()
    doc.add_root(layout)
    doc.js_on_event("document_ready", CustomJS(
        args={"data": data, "w": widgets, "src": src, "spans": spans, "numbers": numbers,
              "exact": exact}, code=PROGRAM))
    return file_html(doc, INLINE, title)


def write_explorer_page(folder: str | Path, data: dict[str, Any], *,
                        title: str = "ankleopt explorer") -> Path:
    """Write ``explorer.html`` of :func:`~ankleopt.optimize.explore.explorer_data`'s ``data``
    into ``folder`` (atomically); return its path."""
    return write_text(Path(folder) / EXPLORER_NAME, explorer_html(data, title=title))


def write_explorer(folder: str | Path, design: Any, *, result: Any = None,
                   title: str = "ankleopt explorer",
                   extra_motors: str | Path | None = None) -> Path:
    """Write ``explorer.html`` for a design into ``folder``; return its path.

    The reports of ``ankleopt study`` and ``ankleopt optimize`` call it to link their explorer,
    opened at their design; any other report can (e.g. a population's).

    Parameters
    ----------
    folder : str or Path
        The output folder.
    design : Design
        The design the page opens at (its first spring is the one it edits).
    result : SimulationResult, optional
        ``simulate(design)``, if already computed.
    title : str
        The page's title.
    extra_motors : str or Path, optional
        A motor CSV added to the bundled catalogue.
    """
    from ankleopt.optimize.explore import explorer_data

    data = explorer_data(design, result=result, extra_motors=extra_motors)
    return write_explorer_page(folder, data, title=title)


def explorer_link(path: Path, what: str) -> str:
    """The paragraph a report links its explorer with (``path``: the page, next to the
    report)."""
    return (f"<p class='box'><b>Design by hand:</b> <a href='{path.name}'>open the explorer "
            f"at {what}</a> ({path.name}, self-contained): change the spring and the drive and "
            f"see the force, power, current, energy per stride and every rating's margin at "
            f"once, exactly; download the result as a design file.</p>")


def explorer_text(path: Path, data: dict[str, Any]) -> str:
    """The console text of ``ankleopt explore``."""
    reference = data["reference"]
    return (f"explore: opened at the design ({data['gait']['load_mode']} mode): "
            f"{reference['electrical_energy_per_stride_J']:.2f} J per stride, peak electrical "
            f"power {reference['peak_electrical_power_W']:.1f} W; open {path.name} in a "
            f"browser (self-contained, works offline)")


__all__ = ["EXPLORER_NAME", "explorer_html", "explorer_link", "explorer_text",
           "write_explorer", "write_explorer_page"]
