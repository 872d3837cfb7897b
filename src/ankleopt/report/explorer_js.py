"""The explorer page's JavaScript: its laws (:mod:`ankleopt.report.explorer_laws_js`), then
the drawing, the controls and the download.

One program, run once when the page is ready (a Bokeh ``DocumentReady`` callback); the widgets'
callbacks only call into it (``window.ankleoptExplorer``).
"""

from __future__ import annotations

from ankleopt.report.explorer_laws_js import LAWS

#: The body of the ``DocumentReady`` callback. Its arguments (Bokeh ``args``): ``data`` (the
#: :func:`ankleopt.optimize.explore.explorer_data` dict), ``w`` (the widgets by name),
#: ``src`` (the data sources by name), ``spans`` (the figures' spans), ``numbers`` and
#: ``exact`` (the two Divs).
PROGRAM = LAWS + r"""
// ---- drawing (mechanism frame M turned by 180 degrees: the shank frame, in mm) -------------
function frameOf(link, j) {  // origin [m] and angle psi [rad] of a link's frame in M
  if (link === "link1") return [0.0, 0.0, G.theta1];
  if (link === "link2") return [0.0, 0.0, A.theta2[j] + Math.PI];
  if (link === "link4") return [G.L1 * Math.cos(G.theta1), G.L1 * Math.sin(G.theta1),
                                A.theta4[j]];
  return [-G.L2 * Math.cos(A.theta2[j]), -G.L2 * Math.sin(A.theta2[j]), A.theta3[j]];
}
function toDrawing(link, j, x, y) {  // a point of a link's frame -> drawing [mm]
  const [ox, oy, psi] = frameOf(link, j);
  const c = Math.cos(psi), s = Math.sin(psi);
  return [-1e3 * (ox + x * c - y * s), -1e3 * (oy + x * s + y * c)];
}
function fromDrawing(link, j, X, Y) {  // drawing [mm] -> the link's frame [m]
  const [ox, oy, psi] = frameOf(link, j);
  const dx = -X / 1e3 - ox, dy = -Y / 1e3 - oy;
  const c = Math.cos(psi), s = Math.sin(psi);
  return [dx * c + dy * s, -dx * s + dy * c];
}
function clamp(x, range) { return Math.min(Math.max(x, range[0]), range[1]); }

const E = {data: D, evaluate: evaluate, designToml: designToml, state: null, result: null,
           error: null, frame: 0, syncing: false, playing: null, drawn: []};
window.ankleoptExplorer = E;
E.state = JSON.parse(JSON.stringify(D.state));

function fmt(x, digits) {
  if (!isFinite(x)) return x > 0 ? "&infin;" : "&minus;&infin;";
  return x.toFixed(digits);
}
function showNumbers() {
  const s = E.result.summary;
  const rows = [
    ["electrical energy per stride", fmt(s.electrical_energy_per_stride_J, 3), "J"],
    ["&nbsp;&nbsp;without / with full regeneration",
     fmt(s.electrical_energy_per_stride_no_regeneration_J, 3) + " / "
     + fmt(s.electrical_energy_per_stride_full_regeneration_J, 3), "J"],
    ["peak electrical power", fmt(s.peak_electrical_power_W, 1), "W"],
    ["peak actuator power", fmt(s.peak_actuator_power_W, 1), "W"],
    ["peak |actuator force|", fmt(s.peak_abs_actuator_force_N, 1), "N"],
    ["spring's peak |force|", fmt(s.spring_peak_abs_force_N, 1), "N"]];
  let html = "<table class='ankleopt-numbers'>";
  for (const r of rows) html += "<tr><td>" + r[0] + "</td><td style='text-align:right'><b>"
    + r[1] + "</b></td><td>" + r[2] + "</td></tr>";
  html += "</table><table class='ankleopt-ratings'><tr><th>rating</th><th>value</th>"
    + "<th>limit</th><th>margin</th></tr>";
  for (const r of E.result.ratings) {
    const digits = r.unit === "A" ? 2 : 1;
    const colour = r.exceeded ? (r.decides ? "#b00" : "#a60") : "#070";
    html += "<tr><td>" + r.label + (r.decides ? "" : " (reported only)") + "</td>"
      + "<td style='text-align:right'>" + fmt(r.value, digits) + " " + r.unit + "</td>"
      + "<td style='text-align:right'>" + fmt(r.limit, digits) + " " + r.unit + "</td>"
      + "<td style='text-align:right;color:" + colour + "'><b>" + fmt(r.margin_pct, 1)
      + " %</b></td></tr>";
  }
  html += "</table>";
  numbers.text = html;
}
function showError(message) {
  numbers.text = "<p style='color:#b00'><b>This design cannot be evaluated:</b> "
    + message + "</p>";
}
function publish() {  // the full-precision numbers (tests read them; JSON keeps every digit)
  exact.text = JSON.stringify({state: E.state, error: E.error,
                               summary: E.result ? E.result.summary : null,
                               ratings: E.result ? E.result.ratings : null});
}

function drawLinkage() {
  const j = E.frame, st = E.state;
  const joint = (link, x) => toDrawing(link, j, x, 0.0);
  const O = [0, 0], Aj = joint("link4", 0.0), B = joint("link3", 0.0),
        P = joint("link3", G.L3);
  src.links.data = {xs: [[O[0], Aj[0]], [O[0], B[0]], [B[0], P[0]], [Aj[0], P[0]],
                         [O[0], P[0]]],
                    ys: [[O[1], Aj[1]], [O[1], B[1]], [B[1], P[1]], [Aj[1], P[1]],
                         [O[1], P[1]]],
                    name: ["link 1 (shank)", "link 2", "link 3 (foot)", "link 4",
                           "ball screw"],
                    color: ["#444", "#1f77b4", "#2ca02c", "#9467bd", "#d62728"],
                    width: [6, 4, 6, 4, 3]};
  src.joints.data = {x: [O[0], Aj[0], B[0], P[0]], y: [O[1], Aj[1], B[1], P[1]],
                     label: ["O", "A", "B", "P"]};
  if (st.pair === "none") {
    src.spring.data = {x: [], y: []};
    src.regions.data = {xs: [], ys: []};
    E.drawn = [];
    E.syncing = true;
    src.points.data = {x: [], y: []};
    E.syncing = false;
    return;
  }
  const [la, lb] = pairLinks(st.pair);
  const pa = toDrawing(la, j, st.a[0], st.a[1]), pb = toDrawing(lb, j, st.b[0], st.b[1]);
  src.spring.data = {x: [pa[0], pb[0]], y: [pa[1], pb[1]]};
  const corners = (link) => {
    const r = D.regions[link], xs = [], ys = [];
    for (const [x, y] of [[r.x[0], r.y[0]], [r.x[1], r.y[0]], [r.x[1], r.y[1]],
                          [r.x[0], r.y[1]]]) {
      const q = toDrawing(link, j, x, y);
      xs.push(q[0]);
      ys.push(q[1]);
    }
    return [xs, ys];
  };
  const ca = corners(la), cb = corners(lb);
  src.regions.data = {xs: [ca[0], cb[0]], ys: [ca[1], cb[1]]};
  E.drawn = [pa[0], pb[0], pa[1], pb[1]];
  E.syncing = true;
  src.points.data = {x: [pa[0], pb[0]], y: [pa[1], pb[1]]};
  E.syncing = false;
}
function drawCurves() {
  const pct = new Float64Array(n);
  for (let j = 0; j < n; j++) pct[j] = 100 * A.cycle[j];
  if (E.result === null) return;
  const lim = E.result.constants.currentLimit;
  const cont = E.result.constants.motor.continuous_current_limit;
  const level = (x) => new Float64Array(n).fill(x);
  src.curves.data = {pct: pct, force: E.result.force, base_force: A.base_force,
                     power: E.result.power, current: E.result.current,
                     peak_hi: level(lim), peak_lo: level(-lim), cont_hi: level(cont),
                     cont_lo: level(-cont)};
}
function drawFrame() {
  const x = 100 * A.cycle[E.frame];
  for (const s of spans.frame) s.location = x;
  drawLinkage();
}

const MM = 1e3;
function syncWidgets() {
  const st = E.state;
  E.syncing = true;
  try {
    w.pair.value = st.pair;
    w.mode.value = st.mode;
    w.stiffness.value = st.stiffness / 1e3;
    w.length_spec.value = st.length_spec;
    w.free_length.value = st.free_length * MM;
    w.preload.value = st.preload;
    if (st.pair !== "none") {
      const [la, lb] = pairLinks(st.pair);
      const ra = D.regions[la], rb = D.regions[lb];
      w.a_x.low = ra.x[0] * MM; w.a_x.high = ra.x[1] * MM;
      w.a_y.low = ra.y[0] * MM; w.a_y.high = ra.y[1] * MM;
      w.b_x.low = rb.x[0] * MM; w.b_x.high = rb.x[1] * MM;
      w.b_y.low = rb.y[0] * MM; w.b_y.high = rb.y[1] * MM;
    }
    w.a_x.value = st.a[0] * MM; w.a_y.value = st.a[1] * MM;
    w.b_x.value = st.b[0] * MM; w.b_y.value = st.b[1] * MM;
    w.exponent.value = st.exponent;
    w.reference_deflection.value = st.reference_deflection * MM;
    w.engage.value = 100 * st.engage;
    w.release.value = 100 * st.release;
    w.lead.value = st.lead * MM;
    w.ratio.value = st.ratio;
    w.motor.value = String(st.motor);
    const code = st.pair === "none" ? 0 : modeCode(st.mode), kind = code >> 2;
    const spring = st.pair !== "none";
    for (const name of ["mode", "stiffness", "a_x", "a_y", "b_x", "b_y"])
      w[name].visible = spring;
    w.length_spec.visible = spring && kind !== CLUTCHED_KIND;
    w.free_length.visible = spring && kind !== CLUTCHED_KIND && st.length_spec !== "preload";
    w.preload.visible = spring && kind !== CLUTCHED_KIND && st.length_spec === "preload";
    w.exponent.visible = w.reference_deflection.visible = spring && kind === NONLINEAR_KIND;
    w.engage.visible = w.release.visible = spring && kind === CLUTCHED_KIND;
  } finally {
    E.syncing = false;
  }
}
function update() {
  try {
    E.result = evaluate(E.state);
    E.error = null;
    showNumbers();
    drawCurves();
  } catch (err) {
    E.error = String(err.message || err);
    E.result = null;
    showError(E.error);
  }
  drawLinkage();
  publish();
}
E.update = update;

// a control changed: name, value in the control's unit
E.set = function (name, value) {
  if (E.syncing) return;
  const st = E.state;
  if (name === "pair") {
    st.pair = value;
    if (value !== "none") {  // the new pair's midpoints and the seed's free length
      const [la, lb] = pairLinks(value);
      st.a = [linkLength(la) / 2.0, 0.0];
      st.b = [linkLength(lb) / 2.0, 0.0];
      const spec = st.length_spec, preload = st.preload;
      st.length_spec = "preload"; st.preload = 0.0;
      try { st.free_length = freeLength(st, modeCode(st.mode)); } catch (err) { }
      st.length_spec = spec; st.preload = preload;
    }
  } else if (name === "mode" || name === "length_spec") {
    st[name] = value;
  } else if (name === "motor") {
    st.motor = parseInt(value, 10);
  } else if (name === "stiffness") {
    st.stiffness = value * 1e3;
  } else if (name === "free_length" || name === "reference_deflection" || name === "lead") {
    st[name] = value / MM;
  } else if (name === "a_x" || name === "a_y" || name === "b_x" || name === "b_y") {
    st[name[0]][name[2] === "x" ? 0 : 1] = value / MM;
  } else if (name === "engage" || name === "release") {
    st[name] = value / 100;
  } else {
    st[name] = value;  // preload [N], exponent, ratio
  }
  syncWidgets();
  update();
};
// the attachment points were dragged on the drawing
E.dragged = function () {
  if (E.syncing || E.state.pair === "none") return;
  const xs = src.points.data.x, ys = src.points.data.y;
  if (xs.length !== 2) { drawLinkage(); return; }
  const d = E.drawn;  // where the page drew them: only a point that moved is a drag
  const moved = [d.length !== 4 || xs[0] !== d[0] || ys[0] !== d[2],
                 d.length !== 4 || xs[1] !== d[1] || ys[1] !== d[3]];
  if (!moved[0] && !moved[1]) return;
  const st = E.state, [la, lb] = pairLinks(st.pair);
  if (moved[0]) {
    const q = fromDrawing(la, E.frame, xs[0], ys[0]);
    st.a = [clamp(q[0], D.regions[la].x), clamp(q[1], D.regions[la].y)];
  }
  if (moved[1]) {
    const q = fromDrawing(lb, E.frame, xs[1], ys[1]);
    st.b = [clamp(q[0], D.regions[lb].x), clamp(q[1], D.regions[lb].y)];
  }
  syncWidgets();
  update();
};
E.setFrame = function (percent) {
  E.frame = Math.min(n - 1, Math.max(0, searchsorted(A.cycle, percent / 100)));
  drawFrame();
};
E.play = function (on) {
  if (E.playing !== null) { clearInterval(E.playing); E.playing = null; }
  if (!on) return;
  E.playing = setInterval(() => {
    const next = (E.frame + Math.max(1, Math.round(n / 100))) % n;
    E.syncing = true;
    w.frame.value = 100 * A.cycle[next];
    E.syncing = false;
    E.frame = next;
    drawFrame();
  }, 50);
};
E.download = function () {
  const text = designToml(E.state);
  const blob = new Blob([text], {type: "application/toml"});
  const link = document.createElement("a");
  link.href = URL.createObjectURL(blob);
  link.download = "explorer_design.toml";
  document.body.appendChild(link);
  link.click();
  setTimeout(() => { URL.revokeObjectURL(link.href); link.remove(); }, 1000);
};
syncWidgets();
update();
drawFrame();
"""

#: The widgets' callbacks: ``widget`` is the control's name in :data:`PROGRAM`.
ON_CHANGE = "if (window.ankleoptExplorer) window.ankleoptExplorer.set(name, cb_obj.value);"
ON_DRAG = "if (window.ankleoptExplorer) window.ankleoptExplorer.dragged();"
ON_FRAME = ("if (window.ankleoptExplorer && !window.ankleoptExplorer.syncing) "
            "window.ankleoptExplorer.setFrame(cb_obj.value);")
ON_PLAY = "if (window.ankleoptExplorer) window.ankleoptExplorer.play(cb_obj.active);"
ON_DOWNLOAD = "if (window.ankleoptExplorer) window.ankleoptExplorer.download();"
