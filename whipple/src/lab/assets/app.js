// whipple lab: the page's script. Every number comes from the whipple
// binary's JSON API (/api/...); this file only draws. No libraries: the
// figures are SVG drawn here, so the page works offline.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const SPEEDS = { from: 0, to: 10, count: 1001 };
const MODE_COLOURS = { weave: "#1f77b4", capsize: "#d62728", castering: "#2ca02c", oscillatory: "#9467bd" };
const CYCLE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"];

const state = {
  bicycles: [],   // the sets the server offers
  start: null,    // the chosen set as loaded (for reset)
  set: null,      // the set being edited: {model, name, parameters, uncertainties, units}
  inFlight: false,
  pending: false,
  lastReport: null,
};

const $ = (id) => document.getElementById(id);

async function api(path, body) {
  const response = await fetch(path, body === undefined ? {} : {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body),
  });
  const data = await response.json();
  if (!response.ok) {
    const error = new Error(data.error || response.statusText);
    error.detail = data;
    throw error;
  }
  return data;
}

function bicycle() {
  const s = state.set;
  return { model: s.model, name: s.name, parameters: s.parameters, uncertainties: s.uncertainties };
}

// ---- the parameter table ----------------------------------------------

/// A slider's range about a start value: ±50 % (angles ±0.5 rad), or
/// about 0 a range that suits the parameter's kind.
function sliderRange(name, value, unit) {
  if (unit === "rad") return [value - 0.5, value + 0.5];
  if (value === 0) {
    const span = unit === "m" ? 0.2 : unit === "kg" ? 5 : unit === "kg m^2" ? 0.5 : 1;
    return [-span, span];
  }
  const a = value * 0.5, b = value * 1.5;
  return [Math.min(a, b), Math.max(a, b)];
}

function buildTable() {
  const rows = $("rows");
  rows.textContent = "";
  const s = state.set;
  for (const name of s.order || Object.keys(s.parameters)) {
    const value = s.parameters[name];
    const unit = ((s.units || {})[name] || "").replace("^2", "²");
    const tr = document.createElement("tr");
    tr.dataset.name = name;
    const [lo, hi] = sliderRange(name, value, unit);
    const sigma = (s.uncertainties || {})[name];
    tr.innerHTML = `<td class="name"></td><td><input type="number" step="any"></td>
      <td><input type="range" min="${lo}" max="${hi}" step="${(hi - lo) / 1000}"></td>
      <td class="unit"></td><td class="sigma"></td>`;
    tr.querySelector(".name").textContent = name;
    tr.querySelector(".unit").textContent = unit;
    tr.querySelector(".sigma").textContent = sigma === undefined ? "" : `± ${+sigma.toPrecision(3)}`;
    const number = tr.querySelector("input[type=number]");
    const slider = tr.querySelector("input[type=range]");
    number.value = value;
    number.setAttribute("aria-label", name);
    slider.value = value;
    slider.setAttribute("aria-label", `${name} slider`);
    number.addEventListener("input", () => {
      const v = Number(number.value);
      if (number.value.trim() === "" || !Number.isFinite(v)) return;
      s.parameters[name] = v;
      slider.value = v;
      schedule();
    });
    slider.addEventListener("input", () => {
      const v = Number(slider.value);
      s.parameters[name] = v;
      number.value = v;
      schedule();
    });
    rows.appendChild(tr);
  }
}

function markBad(parameter) {
  for (const tr of $("rows").children) {
    tr.classList.toggle("bad", parameter !== null && tr.dataset.name === parameter);
  }
}

function choose(set) {
  state.start = JSON.parse(JSON.stringify(set));
  state.set = JSON.parse(JSON.stringify(set));
  $("warnings").textContent = (set.warnings || []).join("\n");
  buildTable();
  schedule();
}

// ---- analysis: one request in flight, the latest edit next ---------------

function schedule() {
  if (state.inFlight) {
    state.pending = true;
    return;
  }
  analyze();
}

async function analyze() {
  state.inFlight = true;
  state.pending = false;
  const started = performance.now();
  try {
    const answer = withPoints(await api("/api/analyze", { bicycle: bicycle(), speeds: SPEEDS, sweep: "columns" }));
    $("analysis-error").textContent = "";
    markBad(null);
    state.lastReport = answer;
    showSummary(answer);
    drawFigure3(answer);
    drawGeometry(answer.geometry);
    $("timing").textContent = `(${(performance.now() - started).toFixed(0)} ms)`;
    document.body.dataset.analyzed = String(Number(document.body.dataset.analyzed || 0) + 1);
  } catch (e) {
    $("analysis-error").textContent = e.message;
    markBad(e.detail ? e.detail.parameter : null);
  } finally {
    state.inFlight = false;
    if (state.pending) analyze();
  }
}

/// The report's sweep, an object per speed as `whipple analyze --json` has
/// it, from the columns the page asks for (a third of the size to carry).
function withPoints(answer) {
  const c = answer.columns;
  if (!c) return answer;
  const w = c.order;
  answer.report.sweep = c.speeds.map((speed, i) => {
    const eigenvalues = [], modes = [];
    for (let k = i * w; k < (i + 1) * w; k++) {
      eigenvalues.push([c.re[k] ?? NaN, c.im[k] ?? NaN]);
      if (c.modes) modes.push(c.mode_names[c.modes[k]]);
    }
    return c.modes ? { speed, eigenvalues, modes } : { speed, eigenvalues };
  });
  delete answer.columns;
  return answer;
}

function showSummary(answer) {
  const r = answer.report;
  const fmt = (v) => (v === null || v === undefined ? "none" : v.toFixed(6));
  const weave = $("weave-speed"), capsize = $("capsize-speed");
  if (answer.model === "whipple") {
    weave.textContent = fmt(r.weave_speed);
    weave.dataset.value = r.weave_speed === null ? "" : String(r.weave_speed);
    capsize.textContent = fmt(r.capsize_speed);
    capsize.dataset.value = r.capsize_speed === null ? "" : String(r.capsize_speed);
  } else {
    weave.textContent = capsize.textContent = "(leaning rider: see the crossings)";
    weave.dataset.value = capsize.dataset.value = "";
  }
  const ranges = (r.stable_speeds || []).map((x) =>
    x.high === null ? `v > ${x.low.toFixed(4)} m/s` : `${x.low.toFixed(4)} < v < ${x.high.toFixed(4)} m/s`);
  $("stable-speeds").textContent = ranges.length ? ranges.join(", ") : "at no speed";
}

// ---- a small SVG chart ----------------------------------------------------

function el(name, attributes, parent) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attributes || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function text(parent, x, y, content, attributes) {
  const t = el("text", { x, y, "font-size": 12, "font-family": "sans-serif", ...attributes }, parent);
  t.textContent = content;
  return t;
}

/// Round ticks over [lo, hi].
function ticks(lo, hi, count) {
  const raw = (hi - lo) / Math.max(count, 1);
  const power = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * power).find((s) => s >= raw) || raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

/// A chart on `svg`: axes with round ticks, then `draw(chart)` with
/// chart.x(v), chart.y(v), chart.line(xs, ys, style), chart.area, ...
function chart(svg, { xlim, ylim, xlabel, ylabel, margin, yticks = true, right = null }) {
  svg.textContent = "";
  const width = Number(svg.getAttribute("width")), height = Number(svg.getAttribute("height"));
  const m = { left: 60, right: 150, top: 14, bottom: 42, ...(margin || {}) };
  const x = (v) => m.left + (v - xlim[0]) / (xlim[1] - xlim[0]) * (width - m.left - m.right);
  const y = (v) => height - m.bottom - (v - ylim[0]) / (ylim[1] - ylim[0]) * (height - m.top - m.bottom);
  el("rect", { x: 0, y: 0, width, height, fill: "#fff" }, svg);
  const clipId = `${svg.id}-clip`;
  const clip = el("clipPath", { id: clipId }, el("defs", {}, svg));
  el("rect", { x: m.left, y: m.top, width: width - m.left - m.right, height: height - m.top - m.bottom }, clip);
  const axes = el("g", {}, svg);
  for (const v of ticks(xlim[0], xlim[1], 10)) {
    el("line", { x1: x(v), x2: x(v), y1: m.top, y2: height - m.bottom, stroke: "#eee" }, axes);
    text(axes, x(v), height - m.bottom + 15, String(+v.toPrecision(6)), { "text-anchor": "middle" });
  }
  for (const v of yticks ? ticks(ylim[0], ylim[1], 8) : []) {
    el("line", { x1: m.left, x2: width - m.right, y1: y(v), y2: y(v), stroke: "#eee" }, axes);
    text(axes, m.left - 6, y(v) + 4, String(+v.toPrecision(6)), { "text-anchor": "end" });
  }
  // A second scale on the right: `right = {lim, label}`, c.y2(v).
  const y2 = right
    ? (v) => height - m.bottom - (v - right.lim[0]) / (right.lim[1] - right.lim[0]) * (height - m.top - m.bottom)
    : null;
  if (right) {
    for (const v of ticks(right.lim[0], right.lim[1], 8)) {
      text(axes, width - m.right + 6, y2(v) + 4, String(+v.toPrecision(6)));
    }
    const at = (m.top + height - m.bottom) / 2, rx = width - m.right + 52;
    const label = text(axes, rx, at, right.label, { "text-anchor": "middle" });
    label.setAttribute("transform", `rotate(-90 ${rx} ${at})`);
  }
  el("rect", { x: m.left, y: m.top, width: width - m.left - m.right, height: height - m.top - m.bottom, fill: "none", stroke: "#444" }, axes);
  text(axes, (m.left + width - m.right) / 2, height - 8, xlabel, { "text-anchor": "middle" });
  const yl = text(axes, 14, (m.top + height - m.bottom) / 2, ylabel, { "text-anchor": "middle" });
  yl.setAttribute("transform", `rotate(-90 14 ${(m.top + height - m.bottom) / 2})`);
  const plot = el("g", { "clip-path": `url(#${clipId})` }, svg);
  const legend = [];
  const c = {
    x, y, y2, svg, plot, width, height, m,
    line(xs, ys, style) {
      const yOf = style.right ? y2 : y;
      let d = "", pen = false;
      for (let i = 0; i < xs.length; i++) {
        const ok = Number.isFinite(xs[i]) && Number.isFinite(ys[i]);
        if (!ok) { pen = false; continue; }
        d += `${pen ? "L" : "M"}${x(xs[i]).toFixed(2)},${yOf(ys[i]).toFixed(2)}`;
        pen = true;
      }
      if (d) el("path", { d, fill: "none", stroke: style.colour, "stroke-width": style.width || 1.8, "stroke-dasharray": style.dash || "" }, plot);
      if (style.label) legend.push(style);
    },
    band(x0, x1, colour, label) {
      el("rect", { x: x(x0), y: m.top, width: Math.max(0, x(x1) - x(x0)), height: height - m.top - m.bottom, fill: colour }, plot);
      if (label) legend.push({ colour, label, band: true });
    },
    marks(list) {
      // Vertical dotted lines with labels at the top, staggered downwards
      // where they would overprint.
      const placed = [];
      for (const { v, label } of list.sort((a, b) => a.v - b.v)) {
        if (!(v >= xlim[0] && v <= xlim[1])) continue;
        el("line", { x1: x(v), x2: x(v), y1: m.top, y2: height - m.bottom, stroke: "#555", "stroke-dasharray": "2,3" }, plot);
        const row = placed.filter((u) => Math.abs(x(u) - x(v)) < 34).length;
        placed.push(v);
        text(svg, x(v) + 3, m.top + 13 + 13 * row, label, { "font-style": "italic" });
      }
    },
    finish() {
      // The legend beside the axes, off the data (beyond a right scale).
      let ly = m.top + 6;
      for (const item of legend) {
        const lx = width - m.right + (right ? 66 : 12);
        if (item.band) el("rect", { x: lx, y: ly - 6, width: 22, height: 10, fill: item.colour }, svg);
        else el("line", { x1: lx, x2: lx + 22, y1: ly, y2: ly, stroke: item.colour, "stroke-width": 2, "stroke-dasharray": item.dash || "" }, svg);
        text(svg, lx + 28, ly + 4, item.label);
        ly += 18;
      }
    },
  };
  return c;
}

// ---- Figure 3 -------------------------------------------------------------

function drawFigure3(answer) {
  const r = answer.report;
  const sweep = r.sweep;
  const speeds = sweep.map((p) => p.speed);
  const width = sweep[0].eigenvalues.length;
  let ylim = [-10, 10];
  if (!$("paper-range").checked) {
    const all = sweep.flatMap((p) => p.eigenvalues.flat()).filter(Number.isFinite);
    ylim = [Math.max(-50, Math.min(...all)), Math.min(50, Math.max(...all))];
    if (!(ylim[1] > ylim[0])) ylim = [-10, 10];
  }
  const c = chart($("figure3"), { xlim: [SPEEDS.from, SPEEDS.to], ylim, xlabel: "forward speed v [m/s]", ylabel: "eigenvalue [1/s]: real solid, imaginary dashed" });
  for (const s of r.stable_speeds || []) c.band(s.low, s.high === null ? SPEEDS.to : Math.min(s.high, SPEEDS.to), "#e5e7eb", "self-stable");
  el("line", { x1: c.x(SPEEDS.from), x2: c.x(SPEEDS.to), y1: c.y(0), y2: c.y(0), stroke: "#000", "stroke-width": 0.8 }, c.plot);
  const labelled = new Set();
  if (answer.model === "whipple") {
    for (let k = 0; k < width; k++) {
      for (const mode of Object.keys(MODE_COLOURS)) {
        const re = sweep.map((p) => (p.modes[k] === mode ? p.eigenvalues[k][0] : NaN));
        if (!re.some(Number.isFinite)) continue;
        const im = sweep.map((p) => (p.modes[k] === mode && p.eigenvalues[k][1] > 0 ? p.eigenvalues[k][1] : NaN));
        const label = labelled.has(mode) ? null : mode;
        labelled.add(mode);
        c.line(speeds, re, { colour: MODE_COLOURS[mode], label });
        c.line(speeds, im, { colour: MODE_COLOURS[mode], dash: "6,4" });
      }
    }
    const marks = [];
    if (r.weave_speed !== null) marks.push({ v: r.weave_speed, label: "v_w" });
    if (r.capsize_speed !== null) marks.push({ v: r.capsize_speed, label: "v_c" });
    for (const d of r.double_roots) if (d.kind === "merge") marks.push({ v: d.speed, label: "v_d" });
    c.marks(marks);
  } else {
    for (let k = 0; k < width; k++) {
      const colour = CYCLE[k % CYCLE.length];
      c.line(speeds, sweep.map((p) => p.eigenvalues[k][0]), { colour, label: k === 0 ? "a colour per root" : null });
      c.line(speeds, sweep.map((p) => (p.eigenvalues[k][1] > 0 ? p.eigenvalues[k][1] : NaN)), { colour, dash: "6,4" });
    }
    c.marks((answer.crossings || []).map((x) => ({ v: x.speed, label: `v = ${x.speed.toFixed(2)}` })));
  }
  c.finish();
}

// ---- the side view ---------------------------------------------------------

/// The uniform elliptical plate with the frame's in-plane moments: semi-axes
/// 2 √(I/m) across the principal axes of [[Ixx, Ixz], [Ixz, Izz]].
function inertiaEllipse(ixx, ixz, izz, m) {
  if (!(m > 0)) return null;
  const mean = (ixx + izz) / 2, diff = (ixx - izz) / 2;
  const radius = Math.hypot(diff, ixz);
  const i1 = mean + radius, i2 = mean - radius;
  const angle = 0.5 * Math.atan2(2 * ixz, ixx - izz); // of the axis of i1 from x
  // The plate is long where the mass is spread: its semi-axis along the
  // axis of i1 is 2 √(i2 / m), and across it 2 √(i1 / m).
  return { a: 2 * Math.sqrt(Math.max(i2, 0) / m), b: 2 * Math.sqrt(Math.max(i1, 0) / m), angle };
}

function drawGeometry(p) {
  const svg = $("geometry");
  const rr = Math.max(p.r_r, 0), rf = Math.max(p.r_f, 0);
  const left = -rr - 0.1, right = p.w + rf + 0.3;
  const top = Math.max(2 * rr, 2 * rf, -p.z_b, -p.z_h, 1.0) + 0.2;
  const width = Number(svg.getAttribute("width")), height = Number(svg.getAttribute("height"));
  const scale = Math.min((width - 170) / (right - left), (height - 50) / (top + 0.05));
  const c = chart(svg, {
    xlim: [left, left + (width - 210) / scale], ylim: [-0.05, -0.05 + (height - 56) / scale],
    xlabel: "x [m]", ylabel: "height [m]", margin: { right: 150 },
  });
  const g = c.plot;
  const X = c.x, Y = c.y;
  el("line", { x1: X(left - 1), x2: X(right + 1), y1: Y(0), y2: Y(0), stroke: "#666" }, g);
  const circle = (cx, cy, r, attributes) => el("ellipse", { cx: X(cx), cy: Y(cy), rx: Math.abs(X(r) - X(0)), ry: Math.abs(Y(r) - Y(0)), ...attributes }, g);
  if (rr > 0) circle(0, rr, rr, { fill: "none", stroke: "#333", "stroke-width": 2 });
  if (rf > 0) circle(p.w, rf, rf, { fill: "none", stroke: "#333", "stroke-width": 2 });
  // The steer axis: through the ground at the trail ahead of the front
  // contact, tilted back by λ from vertical.
  const gx = p.w + p.c, up = top;
  el("line", { x1: X(gx), y1: Y(0), x2: X(gx - Math.tan(p.lambda) * up), y2: Y(up), stroke: "#999", "stroke-dasharray": "8,4" }, g);
  el("line", { x1: X(p.w), y1: Y(-0.02), x2: X(gx), y2: Y(-0.02), stroke: "#d62728", "stroke-width": 3 }, g);
  text(g, X(Math.max(p.w, gx) + rf * 0.35), Y(0.03), `trail c = ${p.c.toFixed(3)} m`, { fill: "#d62728" });
  const bodies = [
    { name: "B", x: p.x_b, z: p.z_b, m: p.m_b, ixx: p.i_bxx, ixz: p.i_bxz, izz: p.i_bzz, colour: "#1f77b4" },
    { name: "H", x: p.x_h, z: p.z_h, m: p.m_h, ixx: p.i_hxx, ixz: p.i_hxz, izz: p.i_hzz, colour: "#2ca02c" },
  ];
  for (const b of bodies) {
    const e = inertiaEllipse(b.ixx, b.ixz, b.izz, b.m);
    if (e) {
      // z points down in the benchmark's frame: drawn with height up, the
      // product of inertia changes sign.
      const deg = (Math.atan2(-Math.sin(e.angle), Math.cos(e.angle)) * 180) / Math.PI;
      el("ellipse", {
        cx: X(b.x), cy: Y(-b.z), rx: Math.abs(X(e.a) - X(0)), ry: Math.abs(Y(e.b) - Y(0)),
        transform: `rotate(${-deg} ${X(b.x)} ${Y(-b.z)})`, fill: b.colour, "fill-opacity": 0.15, stroke: b.colour,
      }, g);
    }
    if (b.m > 0) {
      circle(b.x, -b.z, 0.025, { fill: b.colour });
      text(g, X(b.x) + 8, Y(-b.z) - 6, `${b.name}: ${b.m} kg`, { fill: b.colour });
    }
  }
  for (const [x0, r, m, name] of [[0, rr, p.m_r, "R"], [p.w, rf, p.m_f, "F"]]) {
    if (m > 0) {
      circle(x0, r, 0.02, { fill: "#333" });
      text(g, X(x0) + 6, Y(r) + 16, `${name}: ${m} kg`);
    }
  }
  c.finish();
}

// ---- Figure 4, the handling diagram, the tornado ----------------------------

async function simulate() {
  $("simulate-error").textContent = "";
  try {
    const run = await api("/api/simulate", {
      bicycle: bicycle(),
      speed: Number($("sim-speed").value),
      lean_rate: Number($("sim-lean-rate").value),
      duration: Number($("sim-duration").value),
    });
    const t = run.samples.map((s) => s.t);
    const rates = run.samples.flatMap((s) => [s.phi_dot, s.delta_dot]).filter(Number.isFinite);
    const speeds = run.samples.map((s) => s.speed).filter(Number.isFinite);
    const pad = (lo, hi) => [lo - 0.08 * (hi - lo || 1), hi + 0.08 * (hi - lo || 1)];
    // As the paper's Figure 4: the rates on the left axis, the speed on the right.
    const c = chart($("figure4"), {
      xlim: [0, Math.max(...t, 1e-3)], ylim: pad(Math.min(...rates), Math.max(...rates)),
      xlabel: "time t [s]", ylabel: "lean and steer rate [rad/s]",
      right: { lim: pad(Math.min(...speeds), Math.max(...speeds)), label: "forward speed v [m/s]" },
      margin: { right: 210 },
    });
    c.line(t, run.samples.map((s) => s.phi_dot), { colour: CYCLE[0], label: "lean rate φ̇" });
    c.line(t, run.samples.map((s) => s.delta_dot), { colour: CYCLE[1], label: "steer rate δ̇" });
    c.line(t, run.samples.map((s) => s.speed), { colour: "#000", label: "speed v (right)", right: true });
    c.finish();
    if (run.ending !== "completed") $("simulate-error").textContent = `the run ended early: ${JSON.stringify(run.ending)}`;
  } catch (e) {
    $("simulate-error").textContent = e.message;
  }
}

async function handling() {
  $("handling-error").textContent = "";
  try {
    const speeds = $("turn-speeds").value.split(",").map(Number).filter((v) => Number.isFinite(v) && v > 0);
    const curves = await api("/api/handling", { bicycle: bicycle(), speeds, max_lean: Number($("turn-lean").value), points: 30 });
    const xs = curves.flatMap((c) => c.turns.map((t) => t.lateral_acceleration));
    const ys = curves.flatMap((c) => c.turns.map((t) => t.steer_torque));
    if (!xs.length) throw new Error("no steady turns on these branches");
    const pad = (lo, hi) => [lo - 0.05 * (hi - lo || 1), hi + 0.05 * (hi - lo || 1)];
    const c = chart($("handling-diagram"), { xlim: pad(Math.min(...xs, 0), Math.max(...xs)), ylim: pad(Math.min(...ys, 0), Math.max(...ys, 0)), xlabel: "lateral acceleration v ψ̇ [m/s²]", ylabel: "steer torque T_δ [N m]" });
    curves.forEach((curve, k) => {
      const colour = CYCLE[k % CYCLE.length];
      const a = curve.turns.map((t) => t.lateral_acceleration), torque = curve.turns.map((t) => t.steer_torque);
      const stable = curve.turns.map((t) => t.stable);
      c.line(a, torque.map((v, i) => (stable[i] ? v : NaN)), { colour, label: `v = ${curve.speed} m/s${curve.end ? " (ends)" : ""}` });
      c.line(a, torque.map((v, i) => (!stable[i] || (i > 0 && !stable[i - 1]) || (i + 1 < stable.length && !stable[i + 1]) ? v : NaN)), { colour, dash: "6,4" });
    });
    c.finish();
  } catch (e) {
    $("handling-error").textContent = e.message;
  }
}

async function tornado() {
  $("tornado-error").textContent = "";
  try {
    const report = await api("/api/sensitivity", { bicycle: bicycle() });
    const rows = report.effects.filter((e) => Math.max(Math.abs(e.weave_speed_change || 0), Math.abs(e.capsize_speed_change || 0)) > 0);
    if (!rows.length) throw new Error("neither speed has a derivative here");
    const svg = $("tornado-chart");
    svg.setAttribute("height", 70 + 22 * rows.length);
    const largest = Math.max(...rows.flatMap((e) => [Math.abs(e.weave_speed_change || 0), Math.abs(e.capsize_speed_change || 0)]));
    const c = chart(svg, { xlim: [-1.05 * largest, 1.05 * largest], ylim: [0, rows.length], xlabel: "change for +1 % of the parameter [m/s]", ylabel: "", yticks: false });
    rows.forEach((e, i) => {
      const yTop = c.y(rows.length - i);
      const h = Math.abs(c.y(0) - c.y(1));
      for (const [value, colour, offset] of [[e.weave_speed_change, "#1f5fbf", 0.12], [e.capsize_speed_change, "#c0392b", 0.5]]) {
        if (value === null) continue;
        const x0 = c.x(Math.min(0, value)), x1 = c.x(Math.max(0, value));
        el("rect", { x: x0, y: yTop + offset * h, width: x1 - x0, height: 0.36 * h, fill: colour }, c.plot);
      }
      text(svg, c.m.left - 6, yTop + 0.62 * h, e.parameter, { "text-anchor": "end" });
    });
    c.line([0, 0], [0, rows.length], { colour: "#000", width: 0.8 });
    c.line([NaN], [NaN], { colour: "#1f5fbf", label: "Δv_w" });
    c.line([NaN], [NaN], { colour: "#c0392b", label: "Δv_c" });
    c.finish();
  } catch (e) {
    $("tornado-error").textContent = e.message;
  }
}

// ---- files in and out --------------------------------------------------------

async function loadFile(file) {
  $("file-error").textContent = "";
  const content = await file.text();
  try {
    const set = await api("/api/parse", { text: content, name: file.name });
    set.name = set.name || file.name;
    const option = document.createElement("option");
    option.value = String(state.bicycles.length);
    option.textContent = `${set.name} (loaded)`;
    state.bicycles.push(set);
    $("bicycle").appendChild(option);
    $("bicycle").value = option.value;
    choose(set);
  } catch (e) {
    $("file-error").textContent = e.message;
  }
}

function save(name, blob) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

async function downloadFile(format) {
  try {
    const { text: content } = await api("/api/file", { bicycle: bicycle(), format });
    save(`${state.set.name || "bicycle"}.${format === "yaml" ? "yml" : "txt"}`, new Blob([content], { type: "text/plain" }));
  } catch (e) {
    $("analysis-error").textContent = e.message;
  }
}

function svgText(svg) {
  const copy = svg.cloneNode(true);
  copy.setAttribute("xmlns", SVG);
  return new XMLSerializer().serializeToString(copy);
}

function downloadPlot(id, format) {
  const svg = $(id);
  const source = svgText(svg);
  if (format === "svg") {
    save(`${id}.svg`, new Blob([source], { type: "image/svg+xml" }));
    return;
  }
  const image = new Image();
  image.onload = () => {
    const canvas = document.createElement("canvas");
    canvas.width = 2 * Number(svg.getAttribute("width"));
    canvas.height = 2 * Number(svg.getAttribute("height"));
    const context = canvas.getContext("2d");
    context.scale(2, 2);
    context.drawImage(image, 0, 0);
    canvas.toBlob((blob) => save(`${id}.png`, blob), "image/png");
  };
  image.src = `data:image/svg+xml;charset=utf-8,${encodeURIComponent(source)}`;
}

// ---- start --------------------------------------------------------------------

async function start() {
  for (const span of document.querySelectorAll(".downloads")) {
    for (const format of ["svg", "png"]) {
      const b = document.createElement("button");
      b.type = "button";
      b.textContent = format.toUpperCase();
      b.addEventListener("click", () => downloadPlot(span.dataset.plot, format));
      span.appendChild(b);
    }
  }
  $("paper-range").addEventListener("change", () => state.lastReport && drawFigure3(state.lastReport));
  $("reset").addEventListener("click", () => choose(state.start));
  $("simulate").addEventListener("click", simulate);
  $("handling").addEventListener("click", handling);
  $("tornado").addEventListener("click", tornado);
  $("download-text").addEventListener("click", () => downloadFile("text"));
  $("download-yaml").addEventListener("click", () => downloadFile("yaml"));
  $("file").addEventListener("change", (e) => e.target.files[0] && loadFile(e.target.files[0]));
  $("bicycle").addEventListener("change", () => choose(state.bicycles[Number($("bicycle").value)]));
  state.bicycles = (await api("/api/bicycles")).filter((b) => !b.error);
  state.bicycles.forEach((b, k) => {
    const option = document.createElement("option");
    option.value = String(k);
    option.textContent = b.name;
    $("bicycle").appendChild(option);
  });
  choose(state.bicycles[0]);
}

// For the browser tests and the benchmark: the page's state, and Figure 3
// redrawn from the last answer (the drawing alone, without the request).
window.lab = state;
state.redraw = () => drawFigure3(state.lastReport);

start().catch((e) => { $("analysis-error").textContent = `cannot start: ${e.message}`; });
