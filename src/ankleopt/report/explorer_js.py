"""The explorer page's JavaScript: the spring laws, the drive law, the thermal model, drawing.

One program, run once when the page is ready (a Bokeh ``DocumentReady`` callback); the widgets'
callbacks only call into it (``window.ankleoptExplorer``). The laws repeat ankleopt's Python
operation for operation, so that the page's numbers equal the engine's to round-off:

- the spring basis, length, clutch window and force laws: :mod:`ankleopt.springs.laws`
  (``basis_weights``, ``length_and_slope``, ``acting_stretch``, ``force_law``,
  ``power_factor``, ``clutch_window``, ``in_window``, ``spring_law``) and
  ``Spring.resolved_free_length`` / ``preload_deflection``;
- the drive: :attr:`ankleopt.drive.Drive.law_constants` and the other constants of
  :class:`~ankleopt.drive.Drive`, ``motor_torque``, ``terminal_voltage``, ``accumulate`` and
  ``DriveSummary.from_sums`` (:mod:`ankleopt.drive.law`);
- the ratings and the two-node thermal model's periodic steady state:
  :mod:`ankleopt.drive.ratings`, :mod:`ankleopt.drive.thermal`.

Edit them together: ``tests/test_explorer_browser.py`` compares the page with
:func:`ankleopt.simulate` on random designs.
"""

from __future__ import annotations

#: The body of the ``DocumentReady`` callback. Its arguments (Bokeh ``args``): ``data`` (the
#: :func:`ankleopt.optimize.explore.explorer_data` dict), ``w`` (the widgets by name),
#: ``src`` (the data sources by name), ``spans`` (the figures' spans), ``numbers`` and
#: ``exact`` (the two Divs).
PROGRAM = r"""
const D = data;
const A = D.arrays;
const n = A.cycle.length;
const G = D.geometry;
const MODES = ["linear", "compression-only", "tension-only", "clutched",
               "clutched-compression-only", "clutched-tension-only", "nonlinear",
               "nonlinear-compression-only", "nonlinear-tension-only"];
const SQUARED_LENGTH_FLOOR = 1e-18, POWER_RATIO_FLOOR = 1e-300, MIN_LENGTH = 1e-3;
const LINEAR_KIND = 0, CLUTCHED_KIND = 1, NONLINEAR_KIND = 2;

function modeCode(mode) {
  const i = MODES.indexOf(mode);
  if (i < 0) throw new Error("unknown spring mode " + mode);
  return 4 * Math.floor(i / 3) + i % 3;
}
function pairLinks(pair) {
  const p = pair.split("-");
  return ["link" + p[0], "link" + p[1]];
}
function linkLength(link) { return G["L" + link.slice(-1)]; }

// ---- springs (ankleopt.springs.laws) -------------------------------------------------------
function basisWeights(ax, ay, bx, by) {
  return [ax * ax + ay * ay + (bx * bx + by * by), 1.0, 2 * bx, 2 * by, -2 * ax, -2 * ay,
          -2 * (ax * bx + ay * by), 2 * (ax * by - ay * bx)];
}
function dot8(w, g, j) {
  let s = 0.0;
  for (let k = 0; k < 8; k++) s += w[k] * g[k * n + j];
  return s;
}
function lengthAndSlope(squared, squaredSlope) {
  const length = Math.sqrt(Math.max(squared, SQUARED_LENGTH_FLOOR));
  return [length, 0.5 * squaredSlope / length];
}
function actingStretch(stretch, code) {
  const direction = code & 3;
  if (direction === 1) return Math.min(stretch, 0.0);
  if (direction === 2) return Math.max(stretch, 0.0);
  return stretch;
}
function searchsorted(values, x) {  // numpy's searchsorted, side "left"
  let lo = 0, hi = values.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (values[mid] < x) lo = mid + 1; else hi = mid;
  }
  return lo;
}
function clutchWindow(engage, release) {
  const first = searchsorted(A.cycle, engage);
  const last = searchsorted(A.cycle, release);
  return [first % n, last - first + n * (release <= engage ? 1 : 0)];
}
function inWindow(j, start, count) {
  const end = start + count;
  return (j >= start && j < end) || (j < end - n);
}
function preloadDeflection(sp, code) {
  if (sp.stiffness === 0.0 || sp.preload === 0.0) return 0.0;
  if ((code >> 2) !== NONLINEAR_KIND) return sp.preload / sp.stiffness;
  const reference = sp.reference_deflection;
  const ratio = Math.abs(sp.preload) / (sp.stiffness * reference);
  const size = reference * Math.pow(ratio, 1.0 / sp.exponent);
  return sp.preload < 0 ? -size : size;
}
// the rest length the law uses (a clutched spring's is set by its clutch, below)
function freeLength(sp, code) {
  if (sp.length_spec !== "preload") return sp.free_length;
  const w = basisWeights(sp.a[0], sp.a[1], sp.b[0], sp.b[1]);
  const g = D.basis[sp.pair].at_min;
  let squared = 0.0;
  for (let k = 0; k < 8; k++) squared += w[k] * g[k];
  const length = Math.sqrt(Math.max(squared, SQUARED_LENGTH_FLOOR));
  const free = length - preloadDeflection(sp, code);
  if (!(free > 0)) throw new Error("the preload " + sp.preload + " N gives a free length "
                                   + (free * 1e3).toFixed(3) + " mm <= 0");
  return free;
}
function springOverCycle(sp) {
  const out = {length: new Float64Array(n), slope: new Float64Array(n),
               force: new Float64Array(n), share: new Float64Array(n),
               stretch: new Float64Array(n), engaged: null, rest: NaN};
  if (sp.pair === "none") return out;
  const code = modeCode(sp.mode), kind = code >> 2;
  const basis = D.basis[sp.pair];
  const w = basisWeights(sp.a[0], sp.a[1], sp.b[0], sp.b[1]);
  let minSquared = Infinity, minAt = 0;
  for (let j = 0; j < n; j++) {
    const squared = dot8(w, basis.values, j);
    if (squared < minSquared) { minSquared = squared; minAt = j; }
    const ls = lengthAndSlope(squared, dot8(w, basis.derivatives, j));
    out.length[j] = ls[0];
    out.slope[j] = ls[1];
  }
  if (minSquared < MIN_LENGTH * MIN_LENGTH)
    throw new Error("the attachment points coincide (length "
                    + (Math.sqrt(Math.max(minSquared, 0)) * 1e3).toFixed(3) + " mm < 1 mm) at "
                    + (100 * A.cycle[minAt]).toFixed(1) + " % of the cycle");
  let rest, start = 0, count = 0;
  if (kind === CLUTCHED_KIND) {
    [start, count] = clutchWindow(sp.engage, sp.release);
    rest = out.length[start];
    out.engaged = new Uint8Array(n);
  } else {
    rest = freeLength(sp, code);
  }
  out.rest = rest;
  for (let j = 0; j < n; j++) {
    let stretch = out.length[j] - rest;
    let force = sp.stiffness * actingStretch(stretch, code);
    if (kind === CLUTCHED_KIND) {
      const engaged = inWindow(j, start, count) ? 1.0 : 0.0;
      out.engaged[j] = engaged;
      stretch = stretch * engaged;
      force = force * engaged;
    } else if (kind === NONLINEAR_KIND) {
      force = force * Math.pow(Math.max(Math.abs(actingStretch(stretch, code))
                                        / sp.reference_deflection, POWER_RATIO_FLOOR),
                               sp.exponent - 1.0);
    }
    out.stretch[j] = stretch;
    out.force[j] = force;
    out.share[j] = force * out.slope[j];
  }
  return out;
}

// ---- the drive (ankleopt.drive.parameters, law, ratings, thermal) ---------------------------
function driveConstants(st) {
  const m = D.motors[st.motor], dr = D.drive;
  const leadPerRadian = st.lead / (2.0 * Math.PI);
  const ratio = st.ratio, etaR = dr.reduction_efficiency;
  const driving = leadPerRadian / (ratio * dr.screw_efficiency_driving * etaR);
  const backdriven = leadPerRadian * dr.screw_efficiency_backdriven * etaR / ratio;
  const speedPerVelocity = ratio / leadPerRadian;
  const reflected = m.rotor_inertia + dr.screw_inertia / (ratio * ratio);
  return {motor: m, driving: driving, backdriven: backdriven,
          voltagePerTorque: m.resistance / m.torque_constant,
          speedPerVelocity: speedPerVelocity,
          inertiaPerAcceleration: reflected * speedPerVelocity,
          emfPerVelocity: m.torque_constant * speedPerVelocity,
          currentLimit: dr.amplifier_current_limit === null ? m.current_limit
                                                            : dr.amplifier_current_limit};
}
function thermalStep(tw, th, currentSq, dt, P) {
  const a = (currentSq * P.r_ref * P.alpha - 1.0 / P.r_wh) / P.c_w;
  const b = 1.0 / (P.r_wh * P.c_w);
  const c = 1.0 / (P.r_wh * P.c_h);
  const d = -(1.0 / P.r_wh + 1.0 / P.r_ha) / P.c_h;
  const u = currentSq * P.r_ref * P.heat_offset / P.c_w;
  const halfTrace = 0.5 * (a + d);
  const root = Math.sqrt(0.25 * (a - d) * (a - d) + b * c);
  const lam1 = halfTrace + root, lam2 = halfTrace - root;
  const e1 = Math.exp(lam1 * dt), e2 = Math.exp(lam2 * dt);
  const g1 = lam1 !== 0.0 ? Math.expm1(lam1 * dt) / lam1 : dt;
  const g2 = lam2 !== 0.0 ? Math.expm1(lam2 * dt) / lam2 : dt;
  const span = lam1 - lam2;
  const p11 = (e1 * (a - lam2) - e2 * (a - lam1)) / span;
  const p12 = (e1 - e2) * b / span;
  const p21 = (e1 - e2) * c / span;
  const p22 = (e1 * (d - lam2) - e2 * (d - lam1)) / span;
  const q11 = (g1 * (a - lam2) - g2 * (a - lam1)) / span;
  const q21 = (g1 - g2) * c / span;
  return [p11 * tw + p12 * th + q11 * u, p21 * tw + p22 * th + q21 * u];
}
function periodicThermal(m, current, period) {
  const ambient = D.drive.ambient_temperature, alpha = D.drive.copper_coefficient;
  const P = {r_ref: m.resistance, alpha: alpha,
             heat_offset: 1.0 + alpha * (ambient - m.resistance_temperature),
             r_wh: m.r_wh, r_ha: m.r_ha, c_w: m.c_w, c_h: m.c_h};
  const dt = period / n;
  const sq = new Float64Array(n);
  for (let j = 0; j < n; j++) sq[j] = current[j] * current[j];
  let s0 = [0.0, 0.0], s1 = [1.0, 0.0], s2 = [0.0, 1.0];
  for (let j = 0; j < n; j++) {
    s0 = thermalStep(s0[0], s0[1], sq[j], dt, P);
    s1 = thermalStep(s1[0], s1[1], sq[j], dt, P);
    s2 = thermalStep(s2[0], s2[1], sq[j], dt, P);
  }
  const m11 = s1[0] - s0[0], m12 = s2[0] - s0[0], m21 = s1[1] - s0[1], m22 = s2[1] - s0[1];
  const halfTrace = 0.5 * (m11 + m22), det = m11 * m22 - m12 * m21;
  const disc = halfTrace * halfTrace - det;
  const radius = disc >= 0 ? Math.max(Math.abs(halfTrace + Math.sqrt(disc)),
                                      Math.abs(halfTrace - Math.sqrt(disc)))
                           : Math.sqrt(det);
  if (!(radius < 1.0)) return {peak: Infinity, runaway: true};
  // (I - M) x = c by Gaussian elimination with partial pivoting (LAPACK's gesv)
  let r1 = [1.0 - m11, -m12, s0[0]], r2 = [-m21, 1.0 - m22, s0[1]];
  if (Math.abs(r2[0]) > Math.abs(r1[0])) [r1, r2] = [r2, r1];
  const l = r2[0] / r1[0];
  const x2 = (r2[2] - l * r1[2]) / (r2[1] - l * r1[1]);
  const x1 = (r1[2] - r1[1] * x2) / r1[0];
  let tw = x1, th = x2, peak = -Infinity;
  const winding = new Float64Array(n);
  for (let j = 0; j < n; j++) {
    winding[j] = ambient + tw;
    if (winding[j] > peak) peak = winding[j];
    [tw, th] = thermalStep(tw, th, sq[j], dt, P);
  }
  return {peak: peak, runaway: false, winding: winding};
}
function margin(value, limit) { return 100.0 * (1.0 - value / limit); }

// one design: the page's state -> every curve and number
function evaluate(st) {
  const sp = springOverCycle(st);
  const K = driveConstants(st), m = K.motor, period = D.gait.period;
  const force = new Float64Array(n), torque = new Float64Array(n),
        voltage = new Float64Array(n), current = new Float64Array(n),
        power = new Float64Array(n), speed = new Float64Array(n);
  const inertiaGain = K.inertiaPerAcceleration;
  let sumSq = 0.0, maxTorque = 0.0, maxVoltage = 0.0, sumPower = 0.0, sumPositive = 0.0,
      maxPower = -Infinity, maxLoad = -Infinity, maxForce = 0.0, maxCurrent = 0.0,
      maxSpeed = 0.0, sumCurrentSq = 0.0;
  for (let j = 0; j < n; j++) {
    const f = A.base_force[j] + sp.share[j];
    const v = A.velocity[j];
    force[j] = f;
    const inertia = inertiaGain !== 0.0 ? inertiaGain * A.acceleration[j] : 0.0;
    const emf = K.emfPerVelocity * v;
    const gain = f * v >= 0.0 ? K.driving : K.backdriven;
    const t = gain * f + inertia;
    const u = K.voltagePerTorque * t + emf;
    torque[j] = t;
    voltage[j] = u;
    const p = u * t;
    sumSq = sumSq + t * t;
    maxTorque = Math.max(maxTorque, Math.abs(t));
    maxVoltage = Math.max(maxVoltage, Math.abs(u));
    sumPower = sumPower + p;
    sumPositive = sumPositive + Math.max(p, 0.0);
    maxPower = Math.max(maxPower, p);
    maxLoad = Math.max(maxLoad, f * v);
    maxForce = Math.max(maxForce, Math.abs(f));
    current[j] = t / m.torque_constant;
    power[j] = u * current[j];
    speed[j] = K.speedPerVelocity * v;
    maxCurrent = Math.max(maxCurrent, Math.abs(current[j]));
    maxSpeed = Math.max(maxSpeed, Math.abs(speed[j]));
    sumCurrentSq += current[j] * current[j];
  }
  // DriveSummary.from_sums
  const invKt = 1.0 / m.torque_constant;
  const energyFull = sumPower * invKt / n * period;
  const energyNone = sumPositive * invKt / n * period;
  const currentSq = sumSq * (invKt * invKt);
  const regen = D.drive.regeneration_efficiency;
  const thermal = periodicThermal(m, current, period);
  const ambient = D.drive.ambient_temperature, tMax = m.max_winding_temperature;
  const rms = Math.sqrt(sumCurrentSq / n);
  const ratings = [
    {name: "peak_current", label: "peak current", value: maxCurrent, limit: K.currentLimit,
     unit: "A", decides: true, margin_pct: margin(maxCurrent, K.currentLimit)},
    {name: "bus_voltage", label: "peak voltage", value: maxVoltage, limit: m.voltage_limit,
     unit: "V", decides: true, margin_pct: margin(maxVoltage, m.voltage_limit)},
    {name: "motor_speed", label: "peak motor speed", value: maxSpeed, limit: m.speed_limit,
     unit: "rad/s", decides: true, margin_pct: margin(maxSpeed, m.speed_limit)},
    {name: "winding_temperature", label: "steady-state winding temperature",
     value: thermal.peak, limit: tMax, unit: "C", decides: true,
     margin_pct: isFinite(thermal.peak) ? margin(thermal.peak - ambient, tMax - ambient)
                                        : -Infinity},
    {name: "rms_current", label: "RMS current", value: rms,
     limit: m.continuous_current_limit, unit: "A", decides: false,
     margin_pct: margin(rms, m.continuous_current_limit)}];
  for (const r of ratings) r.exceeded = r.value > r.limit;
  const summary = {
    electrical_energy_per_stride_J: energyNone + regen * (energyFull - energyNone),
    electrical_energy_per_stride_no_regeneration_J: energyNone,
    electrical_energy_per_stride_full_regeneration_J: energyFull,
    copper_loss_energy_per_stride_J: m.resistance * currentSq / n * period,
    peak_electrical_power_W: maxPower * invKt,
    peak_actuator_power_W: maxLoad,
    peak_abs_actuator_force_N: maxForce,
    rms_motor_current_A: Math.sqrt(currentSq / n),
    peak_motor_current_A: maxTorque * invKt,
    peak_motor_voltage_V: maxVoltage,
    peak_winding_temperature_C: thermal.peak,
    thermal_runaway: thermal.runaway,
    spring_rest_length_m: sp.rest,
    spring_peak_abs_force_N: sp.force.reduce((x, y) => Math.max(x, Math.abs(y)), 0.0),
  };
  return {summary: summary, ratings: ratings, force: force, power: power, current: current,
          spring: sp, constants: K};
}

// ---- the design file (ankleopt.design_file) ------------------------------------------------
function num(x) {
  if (!isFinite(x)) return x > 0 ? "inf" : (x < 0 ? "-inf" : "nan");
  const s = String(x);
  return /^-?[0-9]+$/.test(s) ? s + ".0" : s;
}
function designToml(st) {
  let text = D.toml.head;
  if (st.pair !== "none") {
    const code = modeCode(st.mode), kind = code >> 2;
    text += "\n[[springs]]\npair = \"" + st.pair + "\"\nstiffness_N_per_m = "
      + num(st.stiffness) + "\n";
    if (kind !== CLUTCHED_KIND) {
      text += st.length_spec === "preload" ? "preload_N = " + num(st.preload) + "\n"
                                           : "free_length_m = " + num(st.free_length) + "\n";
    }
    text += "attachment_a_x_m = " + num(st.a[0]) + "\nattachment_a_y_m = " + num(st.a[1])
      + "\nattachment_b_x_m = " + num(st.b[0]) + "\nattachment_b_y_m = " + num(st.b[1])
      + "\nmode = \"" + st.mode + "\"\n";
    if (kind === NONLINEAR_KIND)
      text += "exponent = " + num(st.exponent) + "\nreference_deflection_m = "
        + num(st.reference_deflection) + "\n";
    if (kind === CLUTCHED_KIND)
      text += "engage = " + num(st.engage) + "\nrelease = " + num(st.release) + "\n";
  }
  text += "\n[screw]\nlead_m = " + num(st.lead) + "\n" + D.toml.screw;
  text += "\n[reduction]\nratio = " + num(st.ratio) + "\n" + D.toml.reduction;
  text += "\n" + D.motors[st.motor].toml;
  return text;
}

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
