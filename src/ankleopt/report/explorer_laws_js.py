"""The explorer's laws in JavaScript: springs, drive, ratings, thermal model, design file.

The first part of the page's program (:data:`ankleopt.report.explorer_js.PROGRAM`). Each law
repeats ankleopt's Python operation for operation, so that the page's numbers equal the
engine's to round-off:

- the spring basis, length, clutch window and force laws: :mod:`ankleopt.springs.laws`
  (``basis_weights``, ``length_and_slope``, ``acting_stretch``, ``force_law``,
  ``power_factor``, ``clutch_window``, ``in_window``, ``spring_law``) and
  ``Spring.resolved_free_length`` / ``preload_deflection``;
- the drive: :attr:`ankleopt.drive.Drive.law_constants` and the other constants of
  :class:`~ankleopt.drive.Drive`, ``motor_torque``, ``terminal_voltage``, ``accumulate`` and
  ``DriveSummary.from_sums`` (:mod:`ankleopt.drive.law`);
- the ratings and the two-node thermal model's periodic steady state:
  :mod:`ankleopt.drive.ratings`, :mod:`ankleopt.drive.thermal`;
- the design file's text (:mod:`ankleopt.design_file`): the fixed sections come from Python,
  the spring, screw, reduction and motor from the page's state.

Edit them together: ``tests/test_explorer_browser.py`` compares the page with
:func:`ankleopt.simulate` on random designs of every kind.
"""

from __future__ import annotations

#: Defines ``evaluate(state)`` (every curve and number of a page state) and
#: ``designToml(state)`` from ``data`` (:func:`ankleopt.optimize.explore.explorer_data`).
LAWS = r"""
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

"""
