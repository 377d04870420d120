// The subdiv designer page: state, controls, the canvas and the readout.
// Plain ES modules, no build step, nothing fetched from elsewhere.
import { curvature, refine } from "./refine.js";
import { drawAlphaPlot, drawMap } from "./plot.js";

const $ = (id) => document.getElementById(id);
const SVGNS = "http://www.w3.org/2000/svg";
const DEFAULT_POINTS = [[0, 0], [3, -0.6], [5.2, 1], [4.6, 3.6], [2.6, 2.4], [1.2, 4.2],
  [-1.4, 3.2], [-1.1, 1.2]];
const SWEEP_POINTS = 41;
const MAX_DRAWN = 400_000;  // points refined per frame while dragging
const MAP_GRID = [41, 25];

const state = {
  scheme: "wang-li-2018", mask: null, maskParams: "", arity: 2, params: {},
  points: DEFAULT_POINTS.map((p) => [...p]), closed: true, levels: 5, boundary: "reflect",
  comb: false,
};
let schemes = [];
let stencil = null;        // the last good /api/stencil answer
let curve = null;          // Float64Array of the refined points (JS refinement)
let analysis = null;       // /api/analyze
let reg = null;            // /api/regularity
let sweep = { key: null, header: null, points: [], map: null, abort: null };
let view = null;           // {cx, cy, scale}
let selected = null;
let dragging = null;
let generation = 0;        // drops answers to stale stencil requests
let acceptedGeneration = 0;
let analysisGeneration = 0;
let pending = 0;

// --- server -----------------------------------------------------------------------------

function track(delta) {
  pending += delta;
  document.body.dataset.pending = String(pending);
}

async function post(path, body, { raw = false, signal } = {}) {
  track(1);
  try {
    const reply = await fetch(path, {
      method: "POST", headers: { "content-type": "application/json" },
      body: JSON.stringify(body), signal,
    });
    const text = await reply.text();
    let data = null;
    try { data = JSON.parse(text); } catch { /* csv, svg or ndjson */ }
    if (!reply.ok) throw new Error(data && data.error ? data.error : `${reply.status} ${reply.statusText}`);
    return raw ? text : data;
  } finally {
    track(-1);
  }
}

function schemeBody(extra = {}) {
  const body = state.mask !== null
    ? { mask: state.mask, mask_params: state.maskParams, arity: state.arity }
    : { scheme: state.scheme };
  return { ...body, params: { ...state.params }, ...extra };
}

function curveBody(extra = {}) {
  return schemeBody({ points: state.points, levels: state.levels, closed: state.closed,
    boundary: state.boundary, ...extra });
}

// --- messages ---------------------------------------------------------------------------

function showError(message) {
  const box = $("error");
  box.textContent = message;
  box.hidden = false;
}

function clearError() {
  $("error").hidden = true;
  $("error").textContent = "";
}

// --- the scheme -------------------------------------------------------------------------

async function loadStencil() {
  const mine = ++generation;
  let answer;
  try {
    answer = await post("/api/stencil", schemeBody());
  } catch (err) {
    if (mine === generation) {
      showError(err.message);
      if (stencil) {
        const note = document.createElement("span");
        note.className = "small";
        note.textContent = ` (the curve and readout show the last valid scheme, ${stencil.scheme})`;
        $("error").append(note);
      }
    }
    return;
  }
  if (mine !== generation) return;
  acceptedGeneration = mine;
  clearError();
  // the server's convergence check, in the words of `subdiv refine`
  if (answer.warnings && answer.warnings.length) showError(`warning: ${answer.warnings.join("; ")}`);
  const rebuild = !stencil || stencil.scheme_key !== schemeKey()
    || JSON.stringify(stencil.free.map((f) => f.name)) !== JSON.stringify(answer.free.map((f) => f.name));
  stencil = {
    ...answer, scheme_key: schemeKey(),
    mask: { coeffs: answer.float_coefficients, start: answer.start, arity: answer.arity,
      shift: answer.grid_shift },
  };
  state.params = { ...answer.params };
  $("scheme-label").textContent = answer.scheme;
  if (rebuild) buildSliders();
  syncSliders();
  redraw();
  writeHash();
  scheduleAnalysis();
  loadPlot();
}

function schemeKey() {
  return state.mask !== null ? `mask:${state.mask}|${state.maskParams}|${state.arity}`
    : `scheme:${state.scheme}`;
}

function entryOf(name) {
  return schemes.find((s) => s.name === name);
}

function niceValue(x, lo, hi) {
  const step = (hi - lo) / 400;
  const digits = Math.max(0, Math.ceil(-Math.log10(step)) + 1);
  return String(Number(x.toFixed(digits)));
}

function numberOf(text) {
  const t = String(text).trim();
  const frac = t.match(/^([+-]?\d+(?:\.\d*)?)\s*\/\s*(\d+(?:\.\d*)?)$/);
  if (frac) return Number(frac[1]) / Number(frac[2]);
  const x = Number(t);
  return Number.isFinite(x) ? x : null;
}

function buildSliders() {
  const box = $("sliders");
  box.replaceChildren();
  const entry = state.mask === null ? entryOf(state.scheme) : null;
  $("scheme-description").textContent = entry ? entry.description : "typed mask";
  for (const opt of entry ? entry.options : []) {
    const row = document.createElement("div");
    row.className = "slider";
    row.innerHTML = `<div class="top"><span class="name">${opt.name}</span>
      <input class="value" type="number" min="${opt.minimum}" max="${opt.maximum}" step="1"></div>
      <div class="pnote">${opt.note} (${opt.minimum}..${opt.maximum})</div>`;
    const input = row.querySelector("input");
    input.value = state.params[opt.name] ?? opt.default;
    input.dataset.option = opt.name;
    input.addEventListener("change", () => {
      state.params[opt.name] = input.value;
      loadStencil();
    });
    box.append(row);
  }
  for (const free of stencil.free) {
    const [lo, hi] = free.window;
    const row = document.createElement("div");
    row.className = "slider";
    row.innerHTML = `<div class="top"><span class="name">${free.name}</span>
      <input class="value" spellcheck="false" title="Exact values such as 1/16 are kept exact"></div>
      <input type="range" min="${lo}" max="${hi}" step="${(hi - lo) / 400}">
      <div class="ends"><span>${lo}</span><span>${hi}</span></div>
      ${free.note ? `<div class="pnote">${free.note}</div>` : ""}`;
    const range = row.querySelector("input[type=range]");
    const text = row.querySelector("input.value");
    range.dataset.param = free.name;
    text.dataset.param = free.name;
    range.addEventListener("input", () => {
      const value = niceValue(Number(range.value), lo, hi);
      text.value = value;
      state.params[free.name] = value;
      loadStencil();
    });
    text.addEventListener("change", () => {
      state.params[free.name] = text.value.trim();
      loadStencil();
    });
    box.append(row);
  }
}

function syncSliders() {
  for (const free of stencil.free) {
    const value = state.params[free.name];
    const text = document.querySelector(`input.value[data-param="${free.name}"]`);
    const range = document.querySelector(`input[type=range][data-param="${free.name}"]`);
    if (text && document.activeElement !== text) text.value = value;
    const x = numberOf(value);
    if (range && x !== null && document.activeElement !== range) range.value = x;
  }
}

export function setParams(values) {
  Object.assign(state.params, values);
  syncSliders();
  loadStencil();
}

// --- analysis ---------------------------------------------------------------------------

let analysisTimer = null;
function scheduleAnalysis() {
  clearTimeout(analysisTimer);
  for (const id of ["r-sums", "r-cert", "r-alpha", "r-repro", "r-kind", "r-shape"]) {
    $(id).classList.add("pending");
  }
  analysisTimer = setTimeout(runAnalysis, 60);
}

async function runAnalysis() {
  const mine = ++analysisGeneration;
  const body = curveBody();
  const fast = post("/api/analyze", { ...body, regularity: false }).then((a) => {
    if (mine !== analysisGeneration) return;
    analysis = a;
    showCertificate();
  });
  const slow = post("/api/regularity", schemeBody()).then((r) => {
    if (mine !== analysisGeneration) return;
    reg = r;
    showRegularity();
  });
  try {
    await Promise.all([fast, slow]);
  } catch (err) {
    if (mine === analysisGeneration) {
      showError(err.message);
      for (const id of ["r-sums", "r-cert", "r-alpha", "r-repro", "r-kind", "r-shape"]) {
        $(id).classList.remove("pending");
      }
    }
  }
}

function cell(id, html, data = {}) {
  const el = $(id);
  el.innerHTML = html;
  el.classList.remove("pending");
  for (const [k, v] of Object.entries(data)) el.dataset[k] = v;
}

function supText(text) {
  return String(text).replace(/C\^(\w+)/g, "C<sup>$1</sup>");
}

function fmt(x, digits = 6) {
  if (x === null || x === undefined) return "?";
  if (x === "inf") return "∞";
  if (x === "-inf") return "−∞";
  return String(Number(Number(x).toPrecision(digits)));
}

function showCertificate() {
  const sym = analysis.symbol;
  const sums = sym.submask_sums.join(", ");
  cell("r-sums", sym.sum_rules_hold
    ? `<span class="good">hold</span> <span class="small">sub-mask sums ${sums}; (1+z) factor ×${sym.multiplicity}</span>`
    : `<span class="bad">fail</span> <span class="small">sub-mask sums ${sums}: no convergent limit</span>`,
  { holds: String(sym.sum_rules_hold) });
  const cert = analysis.certificate;
  if (cert.smoothness === null || cert.smoothness === undefined) {
    cell("r-cert", `<span class="bad">nothing certified</span> <span class="small">${cert.reason}</span>`,
      { smoothness: "none" });
  } else {
    const w = cert.witness;
    const norm = w.norm ?? fmt(w.norm_float);
    cell("r-cert", `<span class="good">C<sup>${cert.smoothness}</sup></span> <span class="small">norm criterion:
      ‖((1/m)S<sub>${w.n + 1}</sub>)<sup>${w.L}</sup>‖ = ${norm} &lt; 1 (sufficient)</span>`,
    { smoothness: String(cert.smoothness) });
  }
  showShape(analysis.shape);
}

function showShape(shape) {
  if (!shape.applicable) {
    cell("r-shape", `<span class="small">${shape.reason}</span>`, { applicable: "false" });
    return;
  }
  const parts = [];
  for (const prop of ["monotone", "convex"]) {
    const v = shape.check[prop];
    const ver = shape.verification.find((c) => c.property === prop);
    let status;
    if (!v.applicable) status = `<span class="small">not ${prop}</span>`;
    else if (v.certified) status = `<span class="good">${prop}: certified</span>`;
    else status = `<span class="bad">${prop}: not certified</span>`;
    const seen = ver && ver.preserved !== undefined
      ? ` <span class="small">(refinement: ${ver.preserved ? "preserved" : "violated"})</span>` : "";
    parts.push(status + seen);
  }
  cell("r-shape", parts.join("<br>"), { applicable: "true" });
}

function showRegularity() {
  if (reg.alpha === null) {
    cell("r-alpha", `<span class="bad">${reg.verdict}</span>`, { alpha: "none" });
  } else {
    const how = reg.exact ? "exact" : "bounds";
    cell("r-alpha", `<b>${fmt(reg.alpha)}</b> <span class="small">in [${fmt(reg.alpha_lower)},
      ${fmt(reg.alpha_upper)}] (${how})</span><br><span class="${reg.convergent ? "good" : "bad"}">${supText(reg.verdict)}</span>`,
    { alpha: String(reg.alpha), lower: String(reg.alpha_lower), upper: String(reg.alpha_upper) });
  }
  const rep = reg.reproduction;
  cell("r-repro", `degree ${rep.reproduction_degree} <span class="small">(generates degree
    ${rep.generation_degree}, approximation order ${rep.approximation_order})</span>`,
  { degree: String(rep.reproduction_degree) });
  const kind = rep.interpolatory === true ? "interpolatory"
    : rep.interpolatory === false ? "approximating" : "interpolatory for some values";
  cell("r-kind", `${kind}${rep.symmetric ? ", symmetric" : ""}`,
    { interpolatory: String(rep.interpolatory) });
  enforceComb();
  markPlot();
}

// --- curvature comb ---------------------------------------------------------------------

function enforceComb() {
  const box = $("comb-message");
  if (!state.comb) { box.hidden = true; return; }
  if (!reg) return;
  if (!reg.comb.allowed) {
    state.comb = false;
    $("comb").checked = false;
    box.textContent = reg.comb.message;
    box.hidden = false;
    redraw();
    writeHash();
  } else {
    box.hidden = true;
  }
}

function combPaths(flat) {
  const n = flat.length / 2;
  if (n < 3) return ["", ""];
  const kappa = curvature(flat, state.closed);
  let kmax = 0;
  let xmin = Infinity; let xmax = -Infinity; let ymin = Infinity; let ymax = -Infinity;
  for (let i = 0; i < n; i++) {
    kmax = Math.max(kmax, Math.abs(kappa[i]));
    xmin = Math.min(xmin, flat[2 * i]); xmax = Math.max(xmax, flat[2 * i]);
    ymin = Math.min(ymin, flat[2 * i + 1]); ymax = Math.max(ymax, flat[2 * i + 1]);
  }
  const size = Math.max(xmax - xmin, ymax - ymin);
  const scale = (0.1 * size) / Math.max(kmax, 1e-300);
  const step = Math.max(1, Math.floor(n / 200));
  const teeth = [];
  const envelope = [];
  for (let i = 0; i < n; i++) {
    const a = state.closed ? (i - 1 + n) % n : Math.max(i - 1, 0);
    const b = state.closed ? (i + 1) % n : Math.min(i + 1, n - 1);
    const tx = flat[2 * b] - flat[2 * a];
    const ty = flat[2 * b + 1] - flat[2 * a + 1];
    const len = Math.hypot(tx, ty) || 1;
    const nx = -ty / len;
    const ny = tx / len;
    const p = [flat[2 * i], flat[2 * i + 1]];
    const tip = [p[0] - scale * kappa[i] * nx, p[1] - scale * kappa[i] * ny];
    const [sx, sy] = toScreen(p);
    const [ex, ey] = toScreen(tip);
    if (i % step === 0) teeth.push(`M${sx.toFixed(1)} ${sy.toFixed(1)}L${ex.toFixed(1)} ${ey.toFixed(1)}`);
    envelope.push(`${ex.toFixed(1)} ${ey.toFixed(1)}`);
  }
  return [teeth.join(""), `M${envelope.join("L")}${state.closed ? "Z" : ""}`];
}

// --- canvas -----------------------------------------------------------------------------

let canvasSize = null;  // measured once per redraw: reading layout per point is slow
function size() {
  if (canvasSize) return canvasSize;
  const box = $("canvas").getBoundingClientRect();
  return [box.width || 800, box.height || 600];
}

function fitView() {
  const [w, h] = size();
  const xs = state.points.map((p) => p[0]);
  const ys = state.points.map((p) => p[1] ?? 0);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const span = Math.max(x1 - x0, y1 - y0, 1e-9);
  const scale = Math.min(w / ((x1 - x0 || span) * 1.35), h / ((y1 - y0 || span) * 1.35));
  view = { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, scale };
}

function toScreen(p) {
  const [w, h] = size();
  return [w / 2 + (p[0] - view.cx) * view.scale, h / 2 - ((p[1] ?? 0) - view.cy) * view.scale];
}

function toWorld(sx, sy) {
  const [w, h] = size();
  return [view.cx + (sx - w / 2) / view.scale, view.cy - (sy - h / 2) / view.scale];
}

function pathOf(flat, closed) {
  const n = flat.length / 2;
  if (!n) return "";
  const parts = new Array(n);
  for (let i = 0; i < n; i++) {
    const [x, y] = toScreen([flat[2 * i], flat[2 * i + 1]]);
    parts[i] = `${x.toFixed(1)} ${y.toFixed(1)}`;
  }
  return `M${parts.join("L")}${closed ? "Z" : ""}`;
}

// The curve, its comb and the grid are drawn on a canvas under the SVG of the control
// polygon: a 10^4-segment SVG path re-laid out on every frame is several times slower.
const COLOURS = { grid: "#eef0f4", axis: "#dfe3ea", curve: "#1f4e9c", comb: "#e07b1f" };
let combTeeth = "";

function drawGrid(ctx, w, h) {
  const [x0, y1] = toWorld(0, 0);
  const [x1, y0] = toWorld(w, h);
  const raw = (x1 - x0) / 10;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = mag * ([1, 2, 5, 10].find((f) => f * mag >= raw) || 10);
  ctx.lineWidth = 1;
  for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) {
    const [sx] = toScreen([x, 0]);
    ctx.strokeStyle = Math.abs(x) < step / 2 ? COLOURS.axis : COLOURS.grid;
    ctx.beginPath(); ctx.moveTo(Math.round(sx) + 0.5, 0); ctx.lineTo(Math.round(sx) + 0.5, h); ctx.stroke();
  }
  for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step) {
    const [, sy] = toScreen([0, y]);
    ctx.strokeStyle = Math.abs(y) < step / 2 ? COLOURS.axis : COLOURS.grid;
    ctx.beginPath(); ctx.moveTo(0, Math.round(sy) + 0.5); ctx.lineTo(w, Math.round(sy) + 0.5); ctx.stroke();
  }
}

function paint(w, h, teeth, envelope) {
  const cv = $("curve-canvas");
  const dpr = window.devicePixelRatio || 1;
  if (cv.width !== Math.round(w * dpr) || cv.height !== Math.round(h * dpr)) {
    cv.width = Math.round(w * dpr);
    cv.height = Math.round(h * dpr);
  }
  const ctx = cv.getContext("2d");
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  drawGrid(ctx, w, h);
  if (teeth) {
    ctx.strokeStyle = COLOURS.comb;
    ctx.globalAlpha = 0.8;
    ctx.lineWidth = 0.7;
    ctx.stroke(new Path2D(teeth));
    ctx.globalAlpha = 1;
    ctx.lineWidth = 1.2;
    ctx.stroke(new Path2D(envelope));
  }
  if (curve) {
    const n = curve.length / 2;
    const { cx, cy, scale } = view;
    ctx.beginPath();
    for (let i = 0; i < n; i++) {
      const sx = w / 2 + (curve[2 * i] - cx) * scale;
      const sy = h / 2 - (curve[2 * i + 1] - cy) * scale;
      if (i === 0) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
    }
    if (state.closed) ctx.closePath();
    ctx.strokeStyle = COLOURS.curve;
    ctx.lineWidth = 2;
    ctx.lineJoin = "round";
    ctx.stroke();
  }
}

export function redraw() {
  canvasSize = null;
  canvasSize = size();
  if (!view) fitView();
  const [w, h] = canvasSize;
  $("canvas").setAttribute("viewBox", `0 0 ${w} ${h}`);
  $("polygon").setAttribute("d", pathOf(Float64Array.from(state.points.flat()), state.closed));
  curve = null;
  const planned = stencil ? state.points.length * stencil.mask.arity ** state.levels : 0;
  if (planned > MAX_DRAWN) {
    showError(`${state.levels} levels would draw ${planned.toLocaleString("en")} points; the page ` +
              `draws at most ${MAX_DRAWN.toLocaleString("en")}: use fewer levels`);
    $("error").dataset.from = "canvas";
  } else if (stencil) {
    try {
      curve = refine(stencil.mask, state.points, state.levels, state.closed, state.boundary);
      if ($("error").dataset.from === "canvas") { clearError(); delete $("error").dataset.from; }
    } catch (err) {
      showError(err.message);
      $("error").dataset.from = "canvas";
    }
  }
  const [teeth, envelope] = curve && state.comb ? combPaths(curve) : ["", ""];
  combTeeth = teeth;
  paint(w, h, teeth, envelope);
  const handles = $("handles");
  handles.replaceChildren();
  state.points.forEach((p, i) => {
    const [x, y] = toScreen(p);
    const c = document.createElementNS(SVGNS, "circle");
    c.setAttribute("cx", x.toFixed(1));
    c.setAttribute("cy", y.toFixed(1));
    c.setAttribute("r", 6);
    c.dataset.index = i;
    if (i === selected) c.classList.add("selected");
    handles.append(c);
    if (state.points.length <= 40) {
      const t = document.createElementNS(SVGNS, "text");
      t.setAttribute("x", (x + 8).toFixed(1));
      t.setAttribute("y", (y - 8).toFixed(1));
      t.textContent = i;
      handles.append(t);
    }
  });
  $("count").textContent = curve ? ` · ${state.points.length} control points, ${curve.length / 2} curve points` : "";
}

let frameQueued = false;
function queueRedraw() {
  if (frameQueued) return;
  frameQueued = true;
  requestAnimationFrame(() => { frameQueued = false; redraw(); });
}

function nearestEdge(p) {
  const pts = state.points;
  const n = pts.length;
  let best = { d: Infinity, at: n };
  const edges = state.closed ? n : n - 1;
  for (let i = 0; i < edges; i++) {
    const a = pts[i];
    const b = pts[(i + 1) % n];
    const [dx, dy] = [b[0] - a[0], b[1] - a[1]];
    const t = Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy || 1)));
    const d = Math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
    if (d < best.d) best = { d, at: i + 1 };
  }
  if (!state.closed && n > 0) {
    if (Math.hypot(p[0] - pts[0][0], p[1] - pts[0][1]) < best.d) best = { d: 0, at: 0 };
    if (Math.hypot(p[0] - pts[n - 1][0], p[1] - pts[n - 1][1]) <= best.d) best = { d: 0, at: n };
  }
  return best.at;
}

function pointsChanged() {
  redraw();
  writeHash();
  scheduleAnalysis();
}

function deletePoint(i) {
  if (state.points.length <= 2) {
    showError("a polygon needs at least 2 points; add one before deleting this one");
    return;
  }
  state.points.splice(i, 1);
  selected = null;
  pointsChanged();
}

function setupCanvas() {
  const svg = $("canvas");
  let moved = false;
  svg.addEventListener("pointerdown", (e) => {
    if (e.button !== 0) return;
    const i = e.target.dataset && e.target.dataset.index;
    if (i === undefined) return;
    dragging = Number(i);
    selected = dragging;
    moved = false;
    svg.setPointerCapture(e.pointerId);
    e.preventDefault();
    svg.focus();
    redraw();
  });
  svg.addEventListener("pointermove", (e) => {
    if (dragging === null) return;
    const box = svg.getBoundingClientRect();
    state.points[dragging] = toWorld(e.clientX - box.left, e.clientY - box.top);
    moved = true;
    queueRedraw();
  });
  svg.addEventListener("pointerup", () => {
    if (dragging === null) return;
    dragging = null;
    if (moved) pointsChanged();
    svg.dataset.justDragged = "1";
    setTimeout(() => delete svg.dataset.justDragged, 0);
  });
  svg.addEventListener("click", (e) => {
    if (svg.dataset.justDragged || (e.target.dataset && e.target.dataset.index !== undefined)) return;
    const box = svg.getBoundingClientRect();
    const p = toWorld(e.clientX - box.left, e.clientY - box.top);
    const at = nearestEdge(p);
    state.points.splice(at, 0, p);
    selected = at;
    pointsChanged();
  });
  svg.addEventListener("contextmenu", (e) => {
    const i = e.target.dataset && e.target.dataset.index;
    if (i === undefined) return;
    e.preventDefault();
    deletePoint(Number(i));
  });
  document.addEventListener("keydown", (e) => {
    if (selected === null || ["INPUT", "SELECT", "TEXTAREA"].includes(document.activeElement.tagName)) return;
    if (e.key === "Delete" || e.key === "Backspace") {
      e.preventDefault();
      deletePoint(selected);
    }
  });
  new ResizeObserver(() => { redraw(); markPlot(); }).observe(svg);
}

// --- the alpha(t) plot and the (u, v) map -----------------------------------------------

function plotKey() {
  const free = stencil.free.map((f) => f.name);
  const others = Object.entries(state.params).filter(([k]) => free.length !== 1 || k !== free[0]);
  return JSON.stringify([schemeKey(), free, free.length === 1 ? others : []]);
}

async function loadPlot() {
  const free = stencil.free.map((f) => f.name);
  const key = plotKey();
  if (key === sweep.key) { markPlot(); return; }
  if (sweep.abort) sweep.abort.abort();
  sweep = { key, header: null, points: [], map: null, abort: new AbortController() };
  const plot = $("plot");
  plot.replaceChildren();
  plot.hidden = free.length === 0;
  $("plot-note").textContent = "";
  if (free.length === 0) {
    $("plot-title").textContent = "";
    return;
  }
  const mine = sweep;
  if (free.length === 1) {
    $("plot-title").innerHTML = `α over ${free[0]} <span class="small">(C<sup>k</sup> where α &gt; k)</span>`;
    $("plot-note").textContent = "computing… click the plot to choose a value";
    await streamSweep(mine, free[0]);
  } else {
    $("plot-title").innerHTML = `certified C<sup>k</sup> over (${free[0]}, ${free[1]})`;
    $("plot-note").textContent = "computing the map…";
    try {
      mine.map = await post("/api/sweep", schemeBody({ over: free, grid: MAP_GRID, lmax: 3 }),
        { signal: mine.abort.signal });
    } catch (err) {
      if (err.name !== "AbortError" && mine === sweep) showError(err.message);
      return;
    }
    if (mine !== sweep) return;
    $("plot-note").textContent = "norm criterion, L ≤ 3 (sufficient condition) · click the map to choose (u, v)";
    markPlot();
  }
}

async function streamSweep(mine, name) {
  track(1);
  try {
    const reply = await fetch("/api/sweep", {
      method: "POST", headers: { "content-type": "application/json" },
      body: JSON.stringify(schemeBody({ over: name, count: SWEEP_POINTS })), signal: mine.abort.signal,
    });
    if (!reply.ok) {
      const data = await reply.json().catch(() => ({}));
      throw new Error(data.error || `${reply.status}`);
    }
    const reader = reply.body.getReader();
    const decoder = new TextDecoder();
    let buffer = "";
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      buffer += decoder.decode(value, { stream: true });
      let nl;
      while ((nl = buffer.indexOf("\n")) >= 0) {
        const line = JSON.parse(buffer.slice(0, nl));
        buffer = buffer.slice(nl + 1);
        if (mine !== sweep) return;
        if (line.error) throw new Error(line.error);
        if (line.parameter) mine.header = line;
        else if (line.done) $("plot-note").textContent = `${mine.points.length} values of ${name}; exact where the polytope certificate closes, a band where only bounds are known · click the plot to choose a value`;
        else mine.points.push(line);
      }
      markPlot();
    }
  } catch (err) {
    if (err.name !== "AbortError" && mine === sweep) showError(err.message);
  } finally {
    track(-1);
  }
}

function markPlot() {
  if (!stencil) return;
  const free = stencil.free;
  const plot = $("plot");
  if (free.length === 1 && sweep.header) {
    drawAlphaPlot(plot, sweep.header.window, sweep.points, numberOf(state.params[free[0].name]),
      reg && reg.alpha !== null && typeof reg.alpha === "number" ? reg.alpha : null,
      (x) => setParams({ [free[0].name]: niceValue(x, ...free[0].window) }), free[0].name);
  } else if (free.length === 2 && sweep.map) {
    drawMap(plot, sweep.map, free.map((f) => numberOf(state.params[f.name])),
      (u, v) => setParams({ [free[0].name]: niceValue(u, ...free[0].window),
        [free[1].name]: niceValue(v, ...free[1].window) }));
  }
}

// --- import, export, share --------------------------------------------------------------

function download(name, text, type) {
  const link = document.createElement("a");
  link.href = URL.createObjectURL(new Blob([text], { type }));
  link.download = name;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 1000);
}

function designJSON() {
  const body = schemeBody();
  return { ...body, points: state.points, closed: state.closed, levels: state.levels,
    boundary: state.boundary };
}

function setupFiles() {
  $("export-csv").addEventListener("click", () => {
    const d = state.points[0].length;
    const head = ["x", "y", "z"].slice(0, d).join(",");
    // a closed polygon repeats its first point as its last row, as subdiv writes it
    const rows = state.closed ? [...state.points, state.points[0]] : state.points;
    download("polygon.csv", `${head}\n${rows.map((p) => p.join(",")).join("\n")}\n`, "text/csv");
  });
  $("export-json").addEventListener("click", () => {
    download("design.json", `${JSON.stringify(designJSON(), null, 1)}\n`, "application/json");
  });
  $("export-svg").addEventListener("click", async () => {
    try {
      const svg = await post("/api/refine", curveBody({ format: "svg" }), { raw: true });
      download("curve.svg", svg, "image/svg+xml");
    } catch (err) {
      showError(err.message);
    }
  });
  $("import").addEventListener("change", async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    track(1); // reading the file is work in flight too: the page is not settled until done
    let text;
    try {
      text = await file.text();
    } finally {
      track(-1);
    }
    e.target.value = "";
    const format = file.name.toLowerCase().endsWith(".json") ? "json" : "csv";
    try {
      const { points, closed } = await post("/api/import", { text, format });
      state.points = points.map((p) => (p.length === 1 ? [0, p[0]] : p.slice(0, 2)));
      state.closed = closed; // what the file records, else its last point repeating the first
      if (format === "json") {
        const design = JSON.parse(text);
        if (design && typeof design === "object" && !Array.isArray(design)) applyDesign(design);
      }
      selected = null;
      fitView();
      clearError();
      await loadStencil();
      pointsChanged();
    } catch (err) {
      showError(`${file.name}: ${err.message}`);
    }
  });
  $("share").addEventListener("click", async () => {
    writeHash();
    try {
      await navigator.clipboard.writeText(location.href);
      $("share").textContent = "Link copied";
    } catch {
      $("share").textContent = "Link in address bar";
    }
    setTimeout(() => { $("share").textContent = "Share"; }, 1600);
  });
}

function applyDesign(d) {
  if (typeof d.scheme === "string") { state.scheme = d.scheme; state.mask = null; }
  if (typeof d.mask === "string") {
    state.mask = d.mask;
    state.maskParams = Array.isArray(d.mask_params) ? d.mask_params.join(",") : (d.mask_params || "");
    state.arity = Number(d.arity || 2);
  }
  if (d.params && typeof d.params === "object") state.params = { ...d.params };
  if (typeof d.closed === "boolean") state.closed = d.closed;
  if (Number.isInteger(d.levels)) state.levels = d.levels;
  if (typeof d.boundary === "string") state.boundary = d.boundary;
  syncControls();
}

// --- URL hash ---------------------------------------------------------------------------

function writeHash() {
  const q = new URLSearchParams();
  if (state.mask !== null) {
    q.set("mask", state.mask);
    if (state.maskParams) q.set("mask_params", state.maskParams);
    if (state.arity !== 2) q.set("arity", state.arity);
  } else {
    q.set("scheme", state.scheme);
  }
  const params = Object.entries(state.params).map(([k, v]) => `${k}:${v}`).join(",");
  if (params) q.set("params", params);
  q.set("points", state.points.map((p) => p.map((x) => Number(x.toFixed(4))).join(",")).join(";"));
  q.set("closed", state.closed ? "1" : "0");
  q.set("levels", state.levels);
  if (!state.closed && state.boundary !== "reflect") q.set("boundary", state.boundary);
  if (state.comb) q.set("comb", "1");
  const text = [...q].map(([k, v]) => `${k}=${encodeURIComponent(v)}`).join("&");
  history.replaceState(null, "", `#${text}`);
}

function readHash() {
  if (location.hash.length < 2) return false;
  // decodeURIComponent, not URLSearchParams: a "+" typed into a shared link (as in
  // "1/2+w") must stay a plus, not become a space
  const q = new Map(location.hash.slice(1).split("&").filter(Boolean).map((pair) => {
    const at = pair.indexOf("=");
    const key = at < 0 ? pair : pair.slice(0, at);
    let value = at < 0 ? "" : pair.slice(at + 1);
    try { value = decodeURIComponent(value); } catch { /* keep the raw text */ }
    return [key, value];
  }));
  if (q.has("mask")) {
    state.mask = q.get("mask");
    state.maskParams = q.get("mask_params") || "";
    state.arity = Number(q.get("arity") || 2);
  } else if (q.has("scheme")) {
    state.scheme = q.get("scheme");
    state.mask = null;
  }
  state.params = {};
  for (const pair of (q.get("params") || "").split(",").filter(Boolean)) {
    const at = pair.indexOf(":");
    if (at > 0) state.params[pair.slice(0, at)] = pair.slice(at + 1);
  }
  if (q.has("points")) {
    const pts = q.get("points").split(";").map((s) => s.split(",").map(Number));
    if (pts.length >= 2 && pts.every((p) => p.length >= 1 && p.every(Number.isFinite))) state.points = pts;
  }
  if (q.has("closed")) state.closed = q.get("closed") !== "0";
  if (q.has("levels")) state.levels = Math.max(0, Math.min(10, Number(q.get("levels")) || 0));
  if (q.has("boundary")) state.boundary = q.get("boundary");
  state.comb = q.get("comb") === "1";
  return true;
}

// --- controls ---------------------------------------------------------------------------

function syncControls() {
  $("scheme").value = state.mask !== null ? "__mask__" : state.scheme;
  $("mask-controls").hidden = state.mask === null;
  if (state.mask !== null) {
    $("mask").value = state.mask;
    $("mask-params").value = state.maskParams;
    $("arity").value = state.arity;
  }
  $("levels").value = state.levels;
  $("closed").checked = state.closed;
  $("boundary").value = state.boundary;
  $("boundary-label").hidden = state.closed;
  $("comb").checked = state.comb;
}

function setupControls() {
  const picker = $("scheme");
  for (const s of schemes) {
    const opt = document.createElement("option");
    opt.value = s.name;
    opt.textContent = s.name;
    opt.title = s.description;
    picker.append(opt);
  }
  const custom = document.createElement("option");
  custom.value = "__mask__";
  custom.textContent = "type a mask…";
  picker.append(custom);
  picker.addEventListener("change", () => {
    if (picker.value === "__mask__") {
      state.mask = $("mask").value || "[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]";
      state.maskParams = $("mask-params").value || "w";
      state.arity = Number($("arity").value || 2);
    } else {
      state.scheme = picker.value;
      state.mask = null;
    }
    state.params = {};
    syncControls();
    loadStencil();
  });
  const applyMask = () => {
    if ($("mask-params").value !== state.maskParams) state.params = {};
    state.mask = $("mask").value;
    state.maskParams = $("mask-params").value;
    state.arity = Number($("arity").value || 2);
    loadStencil();
  };
  $("apply-mask").addEventListener("click", applyMask);
  for (const id of ["mask", "mask-params", "arity"]) {
    $(id).addEventListener("keydown", (e) => { if (e.key === "Enter") applyMask(); });
  }
  $("levels").addEventListener("input", () => {
    const k = Number($("levels").value);
    if (!Number.isInteger(k) || k < 0 || k > 10) {
      showError("levels must be an integer 0..10 in the designer");
      return;
    }
    state.levels = k;
    pointsChanged();
  });
  $("closed").addEventListener("change", () => {
    state.closed = $("closed").checked;
    syncControls();
    pointsChanged();
  });
  $("boundary").addEventListener("change", () => {
    state.boundary = $("boundary").value;
    pointsChanged();
  });
  $("comb").addEventListener("change", () => {
    state.comb = $("comb").checked;
    if (state.comb && !reg) {
      $("comb-message").textContent = "waiting for the smoothness analysis…";
      $("comb-message").hidden = false;
    }
    enforceComb();
    redraw();
    writeHash();
  });
  $("fit").addEventListener("click", () => { fitView(); redraw(); });
  window.addEventListener("hashchange", () => {
    const before = location.hash;
    if (readHash() && before) { syncControls(); fitView(); stencil = null; loadStencil(); }
  });
}

// --- start ------------------------------------------------------------------------------

async function start() {
  track(1);
  try {
    const reply = await fetch("/api/schemes");
    schemes = await reply.json();
  } catch (err) {
    showError(`cannot reach the subdiv server: ${err.message}`);
    return;
  } finally {
    track(-1);
  }
  readHash();
  setupControls();
  setupCanvas();
  setupFiles();
  syncControls();
  fitView();
  await loadStencil();
}

// What the end-to-end tests read (the page's own state, not a separate code path).
window.designer = {
  state,
  curve: () => (curve ? Array.from(curve) : null),
  combTeeth: () => combTeeth,
  stencil: () => stencil,
  analysis: () => analysis,
  regularity: () => reg,
  toScreen: (p) => toScreen(p),
  // true when every request has been answered and the curve is the one state describes
  settled: () => pending === 0 && stencil !== null && acceptedGeneration === generation
    && JSON.stringify(stencil.params) === JSON.stringify(state.params)
    && !document.querySelector("#readout .pending"),
  redraw,
  refine,
};

start();
