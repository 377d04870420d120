// The alpha(t) plot (one parameter) and the certified C^k map (two), drawn in SVG.
const SVGNS = "http://www.w3.org/2000/svg";
const MARGIN = { left: 34, right: 10, top: 10, bottom: 26 };
const MAP_COLOURS = ["#ffffff", "#e4ecf8", "#bcd0ef", "#8aaee2", "#5383cc", "#2b5aa2", "#163a70"];

function el(name, attrs = {}, text = null) {
  const node = document.createElementNS(SVGNS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== null) node.textContent = text;
  return node;
}

function frame(svg, top = MARGIN.top) {
  const box = svg.getBoundingClientRect();
  const w = box.width || 320;
  const h = box.height || 220;
  svg.setAttribute("viewBox", `0 0 ${w} ${h}`);
  svg.replaceChildren();
  return { w, h, x0: MARGIN.left, x1: w - MARGIN.right, y0: h - MARGIN.bottom, y1: top };
}

function ticks(lo, hi, count = 5) {
  const raw = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = mag * ([1, 2, 5, 10].find((f) => f * mag >= raw) || 10);
  const out = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + 1e-12; t += step) out.push(Number(t.toPrecision(10)));
  return out;
}

const finite = (x) => (typeof x === "number" && Number.isFinite(x) ? x : null);

/**
 * alpha over one parameter: the estimate as a line with dots, the [lower, upper] band,
 * dashed lines at the integers (C^k where alpha > k), the current value marked.
 * `onPick(x)` is called with the parameter value of a click.
 */
export function drawAlphaPlot(svg, window, points, current, currentAlpha, onPick, name = "") {
  const f = frame(svg);
  const [lo, hi] = window;
  const values = points.flatMap((p) => [finite(p.alpha_lower), finite(p.alpha_upper)])
    .concat([finite(currentAlpha)]).filter((x) => x !== null);
  const top = Math.min(Math.max(3.5, ...values.map((v) => Math.ceil(v + 0.25))), 12);
  const bottom = Math.max(Math.min(0, ...values.map((v) => Math.floor(v))), -2);
  const sx = (x) => f.x0 + ((x - lo) / (hi - lo)) * (f.x1 - f.x0);
  const sy = (y) => f.y0 - ((Math.min(Math.max(y, bottom), top) - bottom) / (top - bottom)) * (f.y0 - f.y1);
  svg.append(el("rect", { class: "frame", x: f.x0, y: f.y1, width: f.x1 - f.x0, height: f.y0 - f.y1 }));
  for (let k = Math.ceil(bottom); k <= top; k++) {
    svg.append(el("line", { class: "level", x1: f.x0, x2: f.x1, y1: sy(k), y2: sy(k) }));
    svg.append(el("text", { class: "level-label", x: f.x0 - 5, y: sy(k) + 3, "text-anchor": "end" }, String(k)));
  }
  for (const t of ticks(lo, hi)) {
    svg.append(el("text", { class: "tick", x: sx(t), y: f.y0 + 14, "text-anchor": "middle" }, String(t)));
  }
  const known = points.filter((p) => finite(p.alpha) !== null || p.alpha === "inf")
    .map((p) => ({ x: p.value_float, a: p.alpha === "inf" ? top : p.alpha,
      lo: finite(p.alpha_lower) ?? (p.alpha_lower === "inf" ? top : bottom),
      up: finite(p.alpha_upper) ?? (p.alpha_upper === "inf" ? top : bottom), exact: p.exact }))
    .sort((a, b) => a.x - b.x);
  if (known.length > 1) {
    const band = known.map((p) => `${sx(p.x)},${sy(p.up)}`).concat(
      [...known].reverse().map((p) => `${sx(p.x)},${sy(p.lo)}`));
    svg.append(el("polygon", { class: "band", points: band.join(" ") }));
    svg.append(el("polyline", { class: "alpha", points: known.map((p) => `${sx(p.x)},${sy(p.a)}`).join(" ") }));
  }
  for (const p of known) svg.append(el("circle", { class: "dot", cx: sx(p.x), cy: sy(p.a), r: p.exact ? 2 : 1.4 }));
  if (current !== null && current >= lo && current <= hi) {
    svg.append(el("line", { class: "marker", x1: sx(current), x2: sx(current), y1: f.y1, y2: f.y0 }));
    if (currentAlpha !== null) svg.append(el("circle", { class: "marker-dot", cx: sx(current), cy: sy(currentAlpha), r: 4.5 }));
  }
  svg.append(el("text", { class: "tick", x: f.x0 + 4, y: f.y1 + 11 }, "α"));
  if (name) svg.append(el("text", { class: "tick", x: f.x1, y: f.y0 + 24, "text-anchor": "end" }, name));
  svg.onclick = (e) => {
    const box = svg.getBoundingClientRect();
    const x = lo + ((e.clientX - box.left - f.x0) / (f.x1 - f.x0)) * (hi - lo);
    if (x >= lo && x <= hi) onPick(x);
  };
}

/**
 * The certified-order map of /api/sweep over two parameters (rows follow v, columns u),
 * a legend, the current (u, v) marked; `onPick(u, v)` gets a click.
 */
export function drawMap(svg, map, current, onPick) {
  const f = frame(svg, 24);
  const [[u0, u1], [v0, v1]] = map.window;
  const grid = map.grid.certified_order;
  const rows = grid.length;
  const cols = grid[0].length;
  const legendWidth = 0;
  const x1 = f.x1 - legendWidth;
  const sx = (u) => f.x0 + ((u - u0) / (u1 - u0)) * (x1 - f.x0);
  const sy = (v) => f.y0 - ((v - v0) / (v1 - v0)) * (f.y0 - f.y1);
  const du = (u1 - u0) / (cols - 1);
  const dv = (v1 - v0) / (rows - 1);
  let best = -1;
  for (let i = 0; i < rows; i++) {
    for (let j = 0; j < cols; j++) {
      const k = grid[i][j];
      best = Math.max(best, k);
      const u = u0 + j * du;
      const v = v0 + i * dv;
      const xa = sx(Math.max(u0, u - du / 2));
      const xb = sx(Math.min(u1, u + du / 2));
      const ya = sy(Math.min(v1, v + dv / 2));
      const yb = sy(Math.max(v0, v - dv / 2));
      svg.append(el("rect", { x: xa, y: ya, width: xb - xa + 0.5, height: yb - ya + 0.5,
        fill: MAP_COLOURS[Math.min(k + 1, MAP_COLOURS.length - 1)] }));
    }
  }
  svg.append(el("rect", { class: "frame", x: f.x0, y: f.y1, width: x1 - f.x0, height: f.y0 - f.y1 }));
  for (const t of ticks(u0, u1)) {
    svg.append(el("text", { class: "tick", x: sx(t), y: f.y0 + 14, "text-anchor": "middle" }, String(t)));
  }
  for (const t of ticks(v0, v1, 4)) {
    svg.append(el("text", { class: "tick", x: f.x0 - 5, y: sy(t) + 3, "text-anchor": "end" }, String(t)));
  }
  const [names0, names1] = map.parameters;
  svg.append(el("text", { class: "tick", x: x1, y: f.y0 + 24, "text-anchor": "end" }, names0));
  svg.append(el("text", { class: "tick", x: 4, y: f.y1 + 10 }, names1));
  // legend above the map
  let lx = f.x0;
  for (let k = -1; k <= best; k++) {
    svg.append(el("rect", { x: lx, y: 6, width: 10, height: 10, stroke: "#9aa3b2",
      "stroke-width": 0.5, fill: MAP_COLOURS[Math.min(k + 1, MAP_COLOURS.length - 1)] }));
    const label = k < 0 ? "nothing" : `C${k}`;
    svg.append(el("text", { class: "tick", x: lx + 13, y: 15 }, label));
    lx += label.length * 6 + 22;
  }
  const [u, v] = current;
  if (u !== null && v !== null) {
    svg.append(el("circle", { class: "marker-dot", cx: sx(u), cy: sy(v), r: 5 }));
  }
  svg.onclick = (e) => {
    const box = svg.getBoundingClientRect();
    const pu = u0 + ((e.clientX - box.left - f.x0) / (x1 - f.x0)) * (u1 - u0);
    const pv = v0 + ((f.y0 - (e.clientY - box.top)) / (f.y0 - f.y1)) * (v1 - v0);
    if (pu >= u0 && pu <= u1 && pv >= v0 && pv <= v1) onPick(pu, pv);
  };
}
