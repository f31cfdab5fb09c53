// bikegen explore: the page's behaviour. Every number shown comes from the server's JSON API
// (bikegen.explore.api); this script holds the view's state, draws with Plotly.js and keeps
// the state in the address (a link reproduces the view).
"use strict";

const $ = (id) => document.getElementById(id);
// the figures redrawn on every change; the lane change (a second or more) is solved on demand
const FIGURES = ["eig", "map", "sensitivity", "geometry", "release"];
const MODE_COLOURS = { weave: "#1f77b4", capsize: "#d62728", castering: "#2ca02c" };
const OTHER_COLOURS = ["#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
const PLOT_CONFIG = { displaylogo: false, responsive: true,
                      modeBarButtonsToRemove: ["sendDataToCloud"] };

const view = {
  model: "whipple", bike: "benchmark", uploadName: null,
  base: {}, params: {}, ranges: {},
  eig: { lo: 0, hi: 10, n: 1000 },
  map: { x: null, y: null, xlo: null, xhi: null, ylo: null, yhi: null, n: 200, vmax: 10 },
  by: "max",
  rel: { speed: 5, roll_rate: 0.5, duration: 5 },
  rider: null,              // null, or { name, parameters, file: true for an uploaded file }
  lane: { set: "" },        // "" (this design) or the name of a parameter set
};
let laneRequest = null;     // the request of the lane change shown
let catalogue = null;
let info = null;
let lastData = {};          // figure kind -> its last JSON result
let rearAnimation = null;

// ---- helpers --------------------------------------------------------------------------------
function decode(obj) {
  // a typed-array object {dtype: 'f8', bdata, shape} (bikegen.explore.api.encode) -> Float64Array
  const raw = atob(obj.bdata);
  const bytes = new Uint8Array(raw.length);
  for (let i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
  return new Float64Array(bytes.buffer);
}

function shapeOf(obj) { return obj.shape.split(",").map((s) => parseInt(s, 10)); }

function column(obj, k) {
  const [m, n] = shapeOf(obj);
  const a = decode(obj);
  const out = new Float64Array(m);
  for (let i = 0; i < m; i++) out[i] = a[i * n + k];
  return out;
}

function rows(obj) {
  const [m, n] = shapeOf(obj);
  const a = decode(obj);
  const out = [];
  for (let i = 0; i < m; i++) out.push(Array.from(a.subarray(i * n, (i + 1) * n)));
  return out;
}

function fmt(x, digits = 4) {
  if (x === null || x === undefined || !isFinite(x)) return "none";
  return Number(x).toPrecision(digits).replace(/\.?0+(e|$)/, "$1");
}

async function call(method, url, body, contentType = "application/json") {
  const opts = { method, headers: {} };
  if (body !== undefined) {
    opts.body = contentType === "application/json" ? JSON.stringify(body) : body;
    opts.headers["Content-Type"] = contentType;
  }
  const t0 = performance.now();
  const res = await fetch(url, opts);
  const ms = performance.now() - t0;
  const type = res.headers.get("Content-Type") || "";
  const data = type.includes("json") ? await res.json() : await res.text();
  return { ok: res.ok, status: res.status, data, ms, headers: res.headers.get("Content-Disposition") };
}

function paramMeta(name) { return info.parameters.find((p) => p.name === name); }

function axisTitle(name) {
  const p = paramMeta(name);
  return `${name}: ${p.meaning} (${p.unit})`;
}

function request(kind, extra = {}) {
  const body = { model: view.model, parameters: view.params, ...extra };
  if (view.rider) {
    body.rider = view.rider.parameters;
    // a shipped bicycle by name: the server refuses a rider on one that already has one
    if (view.bike !== "upload") body.bike = view.bike;
  }
  if (kind === "lane" && view.lane.set) body.set = view.lane.set;
  if (kind === "eig") body.speeds = [view.eig.lo, view.eig.hi, view.eig.n];
  if (kind === "map") {
    Object.assign(body, { x: view.map.x, y: view.map.y, xs: [view.map.xlo, view.map.xhi, view.map.n],
                          ys: [view.map.ylo, view.map.yhi, view.map.n], vmax: view.map.vmax });
  }
  if (kind === "sensitivity") body.by = view.by;
  if (kind === "release") Object.assign(body, view.rel);
  return body;
}

// one request in flight per figure; changes made meanwhile are coalesced into one more
const schedulers = {};
function schedule(kind) {
  const s = schedulers[kind] || (schedulers[kind] = { busy: false, again: false });
  if (s.busy) { s.again = true; return; }
  s.busy = true;
  s.again = false;
  draw(kind).catch((err) => showFigureMessage(kind, String(err))).finally(() => {
    s.busy = false;
    if (s.again) schedule(kind);
  });
}

function redrawAll() { for (const k of FIGURES) if (available(k)) schedule(k); }

function available(kind) {
  if (!info) return false;
  if (kind === "eig" || kind === "map") return true;
  return Boolean(info.figures[kind]);
}

function showRiderMessage(text) {
  $("rider-message").textContent = text || "";
  $("rider-message").className = "message" + (text ? " error" : "");
}

function showFigureMessage(kind, text) { $(`summary-${kind}`).textContent = text; }

// ---- messages and validation ------------------------------------------------------------------
function showMessage(text, level) {
  const el = $("message");
  el.textContent = text || "";
  el.className = "message" + (text ? " " + level : "");
}

function markInvalid(names, text) {
  for (const p of info.parameters) {
    const row = $(`row-${p.name}`);
    const bad = names.includes(p.name);
    row.classList.toggle("invalid", bad);
    $(`err-${p.name}`).textContent = bad ? text : "";
  }
}

function handleVerdict(res) {
  // the eigenvalue request is the one whose verdict on the parameters the page shows
  if (res.status === 422 && res.data.field === "rider") {
    markInvalid([], "");
    showMessage("", "");
    showRiderMessage(res.data.error);
    return false;
  }
  showRiderMessage("");
  if (res.status === 422) {
    markInvalid(res.data.names || [], res.data.error);
    showMessage(res.data.error, "error");
    return false;
  }
  markInvalid([], "");
  const warns = (res.data && res.data.warnings) || [];
  showMessage(warns.join("\n"), warns.length ? "warning" : "");
  return true;
}

// ---- the figures -------------------------------------------------------------------------------
async function draw(kind) {
  const res = await call("POST", `/api/${kind}`, request(kind));
  if (kind === "eig") {
    $("status").textContent = `eigenvalues: ${res.ms.toFixed(0)} ms round trip`;
    handleVerdict(res);
  }
  const card = $(`card-${kind}`);
  if (!res.ok) {
    card.classList.add("stale");
    if (res.status !== 422) showFigureMessage(kind, res.data.error || String(res.data));
    return;
  }
  card.classList.remove("stale");
  lastData[kind] = res.data;
  ({ eig: drawEig, map: drawMap, sensitivity: drawSensitivity, geometry: drawGeometry,
     release: drawRelease })[kind](res.data);
}

function drawEig(d) {
  const v = Array.from(decode(d.speeds));
  const k = d.modes.length;
  const traces = [];
  const seen = new Set();
  let other = 0;
  for (let j = 0; j < k; j++) {
    const name = d.modes[j];
    const colour = MODE_COLOURS[name] || OTHER_COLOURS[other++ % OTHER_COLOURS.length];
    const re = Array.from(column(d.re, j));
    const im = Array.from(column(d.im, j), (x) => (Math.abs(x) > 0 ? Math.abs(x) : null));
    traces.push({ x: v, y: re, mode: "lines", name, legendgroup: name, showlegend: !seen.has(name),
                  line: { color: colour, width: 2 }, hovertemplate: `${name} real %{y:.4g} 1/s at %{x:.3f} m/s<extra></extra>` });
    if (im.some((x) => x !== null)) {
      traces.push({ x: v, y: im, mode: "lines", name: `${name} |imag|`, legendgroup: name,
                    showlegend: false, line: { color: colour, width: 1.2, dash: "dash" },
                    hovertemplate: `${name} |imag| %{y:.4g} rad/s at %{x:.3f} m/s<extra></extra>` });
    }
    seen.add(name);
  }
  const shapes = [];
  const annotations = [];
  for (const [lo, hi] of d.stable) {
    shapes.push({ type: "rect", xref: "x", yref: "paper", x0: lo, x1: hi === null ? v[v.length - 1] : Math.min(hi, v[v.length - 1]),
                  y0: 0, y1: 1, fillcolor: "rgba(60,160,60,0.12)", line: { width: 0 }, layer: "below" });
  }
  const names = Object.keys(d.boundaries);
  names.forEach((bname, i) => {
    for (const s of d.boundaries[bname]) {
      const colour = MODE_COLOURS[bname] || "#555";
      shapes.push({ type: "line", xref: "x", yref: "paper", x0: s, x1: s, y0: 0, y1: 1,
                    line: { color: colour, width: 1, dash: "dot" } });
      annotations.push({ x: s, yref: "paper", y: 1 - 0.06 * i, text: `${bname} ${fmt(s, 5)} m/s`,
                         showarrow: false, xanchor: "left", font: { size: 11, color: colour } });
    }
  });
  const layout = {
    margin: { l: 60, r: 10, t: 10, b: 45 }, shapes, annotations,
    xaxis: { title: { text: "speed v (m/s)" }, range: [v[0], v[v.length - 1]] },
    yaxis: { title: { text: "eigenvalue (1/s): real (solid), |imaginary| (dashed)" }, zeroline: true },
    legend: { orientation: "h", y: -0.18 }, uirevision: "eig",
  };
  Plotly.react("plot-eig", traces, layout, PLOT_CONFIG);
  const stable = d.stable.map(([lo, hi]) => `${fmt(lo, 5)} < v < ${hi === null ? "∞" : fmt(hi, 5)} m/s`);
  const bounds = names.map((n) => `${n} ${d.boundaries[n].length ? d.boundaries[n].map((s) => fmt(s, 6)).join(", ") + " m/s" : "none"}`);
  $("summary-eig").textContent = `${bounds.join("; ")}; stable for ${stable.length ? stable.join(", ") : "no speed v > 0"}`;
  $("summary-eig").dataset.boundaries = JSON.stringify(d.boundaries);
}

function drawMap(d) {
  const xs = Array.from(decode(d.xs));
  const ys = Array.from(decode(d.ys));
  const z = rows(d.width).map((r) => r.map((x) => (isNaN(x) ? null : x)));
  let widest = 0;                                   // the colour scale fitted to the data
  for (const r of z) for (const x of r) if (x !== null && x > widest) widest = x;
  const traces = [
    { type: "heatmap", x: xs, y: ys, z, zmin: 0, zmax: widest > 0 ? widest : d.vmax, colorscale: "Viridis",
      colorbar: { title: { text: "stable width (m/s)", side: "right" } },
      hovertemplate: `${d.x} %{x:.4g}, ${d.y} %{y:.4g}: stable over %{z:.3f} m/s<extra></extra>` },
    { type: "scatter", mode: "markers", x: [d.mark[0]], y: [d.mark[1]], name: "this design",
      marker: { symbol: "cross-thin", size: 16, line: { width: 3, color: "#ff2020" } },
      hovertemplate: "this design<extra></extra>" },
  ];
  const layout = { margin: { l: 70, r: 10, t: 10, b: 45 },
                   xaxis: { title: { text: axisTitle(d.x) }, range: [xs[0], xs[xs.length - 1]] },
                   yaxis: { title: { text: axisTitle(d.y) }, range: [ys[0], ys[ys.length - 1]] },
                   showlegend: false, uirevision: `${d.x}/${d.y}` };
  Plotly.react("plot-map", traces, layout, PLOT_CONFIG);
  const w = decode(d.width);
  let stable = 0, valid = 0;
  for (const x of w) if (!isNaN(x)) { valid++; if (x > 0) stable++; }
  $("summary-map").textContent = `width of the stable speed range in (0, ${fmt(d.vmax)}) m/s; `
    + `stable somewhere for ${(100 * stable / Math.max(valid, 1)).toFixed(1)} % of the valid designs`
    + (d.refused ? `; ${d.refused} designs refused by the parameter rules (blank)` : "");
}

function drawSensitivity(d) {
  const top = d.rows.slice(0, 15).reverse();
  const names = top.map((r) => r[0]);
  const traces = [
    { type: "bar", orientation: "h", y: names, x: top.map((r) => r[2]), name: "weave speed",
      marker: { color: MODE_COLOURS.weave } },
    { type: "bar", orientation: "h", y: names, x: top.map((r) => r[4]), name: "capsize speed",
      marker: { color: MODE_COLOURS.capsize } },
  ];
  const layout = { barmode: "group", margin: { l: 60, r: 10, t: 10, b: 45 },
                   xaxis: { title: { text: "elasticity (p / v) dv/dp (dimensionless)" }, zeroline: true },
                   yaxis: { automargin: true }, legend: { orientation: "h", y: -0.18 } };
  Plotly.react("plot-sensitivity", traces, layout, PLOT_CONFIG);
  const r = d.rows[0];
  $("summary-sensitivity").textContent = r ? `largest: ${r[0]} (weave ${fmt(r[2])}, capsize ${fmt(r[4])}); `
    + `the 15 largest of ${d.rows.length} shown, all in the CSV` : "";
}

function drawGeometry(d) {
  const shapes = d.wheels.map((w) => ({ type: "circle", xref: "x", yref: "y", x0: w.x - w.r, x1: w.x + w.r,
                                        y0: w.h - w.r, y1: w.h + w.r, line: { color: "#333", width: 2 } }));
  const [a0, a1] = d.steer_axis;
  shapes.push({ type: "line", x0: a0[0], y0: a0[1], x1: a1[0], y1: a1[1], line: { color: "#555", dash: "dash", width: 1.5 } });
  const [f0, f1] = d.fork_offset;
  shapes.push({ type: "line", x0: f0[0], y0: f0[1], x1: f1[0], y1: f1[1], line: { color: "#555", width: 1.5 } });
  const [t0, t1] = d.trail;
  shapes.push({ type: "line", x0: t0[0], y0: -0.02, x1: t1[0], y1: -0.02, line: { color: "#d62728", width: 4 } });
  const xsAll = [0 - d.wheels[0].r, d.wheels[1].x + d.wheels[1].r, a1[0], t1[0]];
  const lo = Math.min(...xsAll) - 0.1, hi = Math.max(...xsAll) + 0.1;
  shapes.push({ type: "line", x0: lo, y0: 0, x1: hi, y1: 0, line: { color: "#999", width: 1 } });
  const mc = d.mass_centres;
  const traces = [
    { type: "scatter", mode: "markers+text", x: mc.map((c) => c.x), y: mc.map((c) => c.h),
      text: mc.map((c) => c.body), textposition: "top center", textfont: { size: 10 },
      marker: { size: mc.map((c) => 8 + 34 * Math.sqrt(c.relative)), color: "rgba(31,119,180,0.55)",
                line: { color: "#1f4e79", width: 1 } },
      customdata: mc.map((c) => c.mass), name: "mass centres",
      hovertemplate: "%{text}: %{customdata:.3g} kg at x %{x:.3f} m, height %{y:.3f} m<extra></extra>" },
    ...(d.rider ? [{ type: "scatter", mode: "markers+text", x: [d.rider.x], y: [d.rider.h], name: "rider",
      text: ["rider (in B)"], textposition: "bottom center", textfont: { size: 10, color: "#8c564b" },
      marker: { symbol: "circle-open", size: 14, line: { color: "#8c564b", width: 2 } },
      hovertemplate: `rider ${fmt(d.rider.mass)} kg at x %{x:.3f} m, height %{y:.3f} m (included in B)<extra></extra>` }] : []),
    { type: "scatter", mode: "markers", x: [d.total.x], y: [d.total.h], name: "whole bicycle",
      marker: { symbol: "circle-x", size: 14, color: "#fff", line: { color: "#000", width: 2 } },
      hovertemplate: `whole bicycle ${fmt(d.total.mass)} kg at x %{x:.3f} m, height %{y:.3f} m<extra></extra>` },
  ];
  const top = Math.max(a1[1], ...mc.map((c) => c.h)) + 0.1;
  const layout = { shapes, showlegend: false, margin: { l: 55, r: 10, t: 10, b: 45 },
                   annotations: [{ x: (t0[0] + t1[0]) / 2, y: -0.02, yshift: -12, showarrow: false,
                                   text: `trail ${fmt(t1[0] - t0[0])} m`, font: { size: 11, color: "#d62728" } }],
                   xaxis: { title: { text: "x, forward from the rear contact (m)" }, range: [lo, hi] },
                   yaxis: { title: { text: "height (m)" }, range: [-0.15, top], scaleanchor: "x" } };
  Plotly.react("plot-geometry", traces, layout, PLOT_CONFIG);
  $("summary-geometry").textContent = `fork offset ${fmt(d.offset)} m; mass centre of the whole bicycle `
    + `${fmt(d.total.mass)} kg at x ${fmt(d.total.x)} m, height ${fmt(d.total.h)} m`
    + (d.rider ? `; the rear frame B includes the rider (${fmt(d.rider.mass)} kg)` : "");
}

function drawRelease(d) {
  const t = Array.from(decode(d.t));
  const deg = (a) => Array.from(decode(a), (x) => (x * 180) / Math.PI);
  const traces = [
    { x: t, y: deg(d.roll), name: "roll", line: { color: "#1f77b4" }, hovertemplate: "roll %{y:.3f} deg at %{x:.2f} s<extra></extra>" },
    { x: t, y: deg(d.steer), name: "steer", yaxis: "y2", line: { color: "#ff7f0e" }, hovertemplate: "steer %{y:.3f} deg at %{x:.2f} s<extra></extra>" },
  ];
  const layout = { margin: { l: 60, r: 10, t: 10, b: 45 }, showlegend: false, grid: { rows: 2, columns: 1 },
                   xaxis: { title: { text: "time (s)" }, range: [0, d.duration], anchor: "y2" },
                   yaxis: { title: { text: "roll (deg)" }, domain: [0.55, 1] },
                   yaxis2: { title: { text: "steer (deg)" }, domain: [0, 0.45] } };
  Plotly.react("plot-release", traces, layout, PLOT_CONFIG);
  $("summary-release").textContent = `released at ${fmt(d.speed)} m/s with roll rate ${fmt(d.roll_rate)} rad/s: `
    + (d.fell ? `falls at t = ${fmt(d.fall_time)} s` : `upright after ${fmt(d.duration)} s`)
    + (d.note && !d.fell ? ` (${d.note})` : "");
  drawRear(0);
}

// ---- the lane change ----------------------------------------------------------------------------
function laneAvailable() { return available("lane") && catalogue.optimal.available; }

function syncLane() {
  const sel = $("lane-set");
  sel.textContent = "";
  sel.add(new Option("this design", ""));
  for (const b of info.bikes) sel.add(new Option(`${b} (as shipped)`, b));
  sel.value = info.bikes.includes(view.lane.set) ? view.lane.set : "";
  const card = $("card-lane");
  card.classList.toggle("unavailable", !available("lane"));
  $("lane-solve").disabled = !laneAvailable();
  if (!available("lane")) showFigureMessage("lane", `not available for the model ${view.model}`);
  else if (!catalogue.optimal.available) {
    $("lane-message").textContent = catalogue.optimal.message;
    $("lane-message").className = "message warning";
  }
}

let laneTimer = null;
async function solveLane() {
  if (!laneAvailable()) return;
  const body = request("lane");
  const btn = $("lane-solve");
  btn.disabled = true;
  const msg = $("lane-message");
  const t0 = performance.now();
  const tick = () => {
    msg.textContent = `solving with IPOPT (about a second or more) … ${((performance.now() - t0) / 1000).toFixed(1)} s`;
  };
  msg.className = "message solving";
  tick();
  laneTimer = setInterval(tick, 100);
  $("card-lane").classList.add("solving");
  try {
    const res = await call("POST", "/api/lane", body);
    if (!res.ok) {
      msg.textContent = res.data.error || String(res.data);
      msg.className = "message error";
      return;
    }
    laneRequest = body;
    lastData.lane = res.data;
    msg.textContent = "";
    msg.className = "message";
    drawLane(res.data, (performance.now() - t0) / 1000);
  } finally {
    clearInterval(laneTimer);
    btn.disabled = !laneAvailable();
    $("card-lane").classList.remove("solving");
  }
}

function markLaneStale() {
  // the lane change shown is of an earlier design: said so until it is solved again
  if (!laneRequest || view.lane.set) return;
  if (JSON.stringify(request("lane")) !== JSON.stringify(laneRequest)) {
    $("lane-message").textContent = "the lane change shown is of an earlier design: Solve again for this one";
    $("lane-message").className = "message warning";
  } else if ($("lane-message").className.includes("warning")) {
    $("lane-message").textContent = "";
    $("lane-message").className = "message";
  }
}

function drawLane(d, seconds) {
  const t = Array.from(decode(d.t));
  const deg = (a) => Array.from(decode(a), (x) => (x * 180) / Math.PI);
  const traces = [
    { x: Array.from(decode(d.target_q1)), y: Array.from(decode(d.target_q2)), name: "target",
      line: { color: "#000", dash: "dash", width: 1 }, hovertemplate: "target %{y:.4f} m at q1 %{x:.3f} m<extra></extra>" },
    { x: Array.from(decode(d.q1)), y: Array.from(decode(d.q2)), name: "rear contact",
      line: { color: "#1f77b4", width: 2 }, hovertemplate: "rear contact q2 %{y:.4f} m at q1 %{x:.3f} m<extra></extra>" },
    { x: t, y: deg(d.roll), name: "roll", xaxis: "x2", yaxis: "y2", line: { color: "#9467bd" },
      hovertemplate: "roll %{y:.3f} deg at %{x:.3f} s<extra></extra>" },
    { x: t, y: deg(d.steer), name: "steer", xaxis: "x2", yaxis: "y2", line: { color: "#ff7f0e" },
      hovertemplate: "steer %{y:.3f} deg at %{x:.3f} s<extra></extra>" },
  ];
  const colours = { Tp: "#2ca02c", T7: "#d62728" };
  const labels = { Tp: "pedal torque Tp", T7: "steer torque T7" };
  for (const n of Object.keys(d.torques)) {
    traces.push({ x: t, y: Array.from(decode(d.torques[n])), name: labels[n] || n, xaxis: "x3", yaxis: "y3",
                  line: { color: colours[n] || "#555" }, hovertemplate: `${n} %{y:.4g} N m at %{x:.3f} s<extra></extra>` });
  }
  const layout = {
    margin: { l: 60, r: 10, t: 10, b: 45 }, legend: { orientation: "h", y: -0.16 },
    grid: { rows: 2, columns: 2, pattern: "independent" },
    xaxis: { title: { text: "longitudinal position q1 (m)" }, domain: [0, 1], anchor: "y" },
    yaxis: { title: { text: "lateral position q2 (m)" }, domain: [0.64, 1] },
    xaxis2: { title: { text: "time (s)" }, domain: [0, 0.47], anchor: "y2" },
    yaxis2: { title: { text: "angle (deg)" }, domain: [0, 0.4] },
    xaxis3: { title: { text: "time (s)" }, domain: [0.55, 1], anchor: "y3" },
    yaxis3: { title: { text: "torque (N m)" }, domain: [0, 0.4] },
  };
  Plotly.react("plot-lane", traces, layout, PLOT_CONFIG);
  const verdict = d.success ? "solved" : "not solved";
  $("summary-lane").textContent = `${d.for}: ${verdict} (IPOPT: ${d.status}, ${d.iterations} iterations, `
    + `${fmt(d.solve_seconds, 3)} s solving, ${fmt(seconds, 3)} s round trip); cost ${fmt(d.cost, 5)}, `
    + `tracking cost ${fmt(d.tracking_cost, 5)} m² s, input cost ${fmt(d.input_cost, 5)} N² m² s, `
    + `mean tracking error ${fmt(d.mean_tracking_error, 4)} m`;
  $("summary-lane").dataset.result = JSON.stringify({ cost: d.cost, iterations: d.iterations, status: d.status, success: d.success });
}

// the rear view: the bicycle seen from behind, leaning by the roll angle, the handlebar turned
function drawRear(i) {
  const d = lastData.release;
  const canvas = $("rear-view");
  const g = canvas.getContext("2d");
  g.clearRect(0, 0, canvas.width, canvas.height);
  if (!d) return;
  const roll = decode(d.roll), steer = decode(d.steer), t = decode(d.t);
  i = Math.min(i, roll.length - 1);
  const geo = lastData.geometry;
  const h = geo && geo.total.h ? geo.total.h : 1.0;
  const bar = geo ? geo.steer_axis[1][1] : 1.1;
  const scale = (canvas.height - 30) / (1.25 * Math.max(bar, h));
  const cx = canvas.width / 2, cy = canvas.height - 15;
  const phi = roll[i], delta = steer[i];
  const at = (lateral, height) => [cx + scale * (lateral * Math.cos(phi) + height * Math.sin(phi)),
                                    cy - scale * (height * Math.cos(phi) - lateral * Math.sin(phi))];
  g.strokeStyle = "#999"; g.lineWidth = 1;
  g.beginPath(); g.moveTo(0, cy); g.lineTo(canvas.width, cy); g.stroke();
  g.strokeStyle = "#333"; g.lineWidth = 6;
  const w0 = at(0, 0), w1 = at(0, bar);
  g.beginPath(); g.moveTo(...w0); g.lineTo(...w1); g.stroke();
  const half = 0.3 * Math.cos(delta);
  const b0 = at(-half, bar), b1 = at(half, bar);
  g.strokeStyle = "#ff7f0e"; g.lineWidth = 4;
  g.beginPath(); g.moveTo(...b0); g.lineTo(...b1); g.stroke();
  const m = at(0, h);
  g.fillStyle = "rgba(31,119,180,0.7)";
  g.beginPath(); g.arc(m[0], m[1], 12, 0, 2 * Math.PI); g.fill();
  $("rear-caption").textContent = `t ${t[i].toFixed(2)} s: roll ${(phi * 180 / Math.PI).toFixed(1)} deg, steer ${(delta * 180 / Math.PI).toFixed(1)} deg`;
}

function playRear() {
  if (rearAnimation) cancelAnimationFrame(rearAnimation);
  const d = lastData.release;
  if (!d) return;
  const t = decode(d.t);
  const start = performance.now();
  const step = (now) => {
    const s = (now - start) / 1000;
    let i = 0;
    while (i < t.length - 1 && t[i] < s) i++;
    drawRear(i);
    rearAnimation = i < t.length - 1 ? requestAnimationFrame(step) : null;
  };
  rearAnimation = requestAnimationFrame(step);
}

// ---- the parameter controls ------------------------------------------------------------------
function buildControls() {
  const box = $("parameters");
  box.textContent = "";
  const groups = [];
  for (const p of info.parameters) if (!groups.includes(p.group)) groups.push(p.group);
  for (const group of groups) {
    const fs = document.createElement("fieldset");
    const legend = document.createElement("legend");
    legend.textContent = group;
    fs.appendChild(legend);
    for (const p of info.parameters.filter((q) => q.group === group)) fs.appendChild(paramRow(p));
    box.appendChild(fs);
  }
  syncControls();
}

function paramRow(p) {
  const row = document.createElement("div");
  row.className = "param";
  row.id = `row-${p.name}`;
  row.innerHTML = `<label for="num-${p.name}" title="${p.meaning}">${p.name} <span class="unit">${p.unit}</span></label>`
    + `<input type="range" id="rng-${p.name}" aria-label="${p.name} slider">`
    + `<input type="number" id="num-${p.name}" step="any" aria-label="${p.name}">`
    + `<div class="valid" id="valid-${p.name}"></div><div class="err" id="err-${p.name}"></div>`;
  const rng = row.querySelector("input[type=range]");
  const num = row.querySelector("input[type=number]");
  rng.addEventListener("input", () => {
    view.params[p.name] = parseFloat(rng.value);
    num.value = String(+parseFloat(rng.value).toPrecision(6));
    changed();
  });
  num.addEventListener("input", () => {
    // an empty or unreadable field is sent as null: the server answers with the API's message
    const x = num.value.trim() === "" ? NaN : Number(num.value);
    view.params[p.name] = isFinite(x) ? x : null;
    if (isFinite(x)) rng.value = String(x);
    changed();
  });
  return row;
}

function syncControls() {
  for (const p of info.parameters) {
    const [lo, hi] = view.ranges[p.name];
    const value = view.params[p.name];
    const rng = $(`rng-${p.name}`);
    const lo2 = Math.min(lo, value), hi2 = Math.max(hi, value);
    rng.min = String(lo2); rng.max = String(hi2); rng.step = String((hi2 - lo2) / 1000);
    rng.value = String(value);
    $(`num-${p.name}`).value = String(value);
    $(`valid-${p.name}`).textContent = `${p.meaning}; valid: ${p.rules.length ? p.rules.join("; ") : "any finite value"}; slider ${fmt(lo2)} to ${fmt(hi2)}`;
  }
}

// ---- figure options ------------------------------------------------------------------------------
function fillMapAxes() {
  for (const id of ["map-x", "map-y"]) {
    const sel = $(id);
    sel.textContent = "";
    for (const p of info.parameters) sel.add(new Option(p.name, p.name));
  }
  $("map-x").value = view.map.x;
  $("map-y").value = view.map.y;
}

function resetMapRange(axis) {
  const name = view.map[axis];
  const [lo, hi] = view.ranges[name];
  view.map[axis + "lo"] = lo;
  view.map[axis + "hi"] = hi;
}

// ---- the rider -----------------------------------------------------------------------------------
function syncRider() {
  const box = $("rider-box");
  box.style.display = info.riders.length ? "" : "none";
  const sel = $("rider");
  sel.textContent = "";
  sel.add(new Option("none", ""));
  for (const r of info.riders) sel.add(new Option(r, r));
  if (view.rider && view.rider.file) sel.add(new Option(`uploaded: ${view.rider.name}`, "upload"));
  if (!info.riders.length) view.rider = null;
  sel.value = view.rider ? (view.rider.file ? "upload" : view.rider.name) : "";
  const r = view.rider;
  $("rider-summary").textContent = r
    ? `${r.name}: ${fmt(r.parameters.mB)} kg, mass centre x ${fmt(r.parameters.xB)} m, z ${fmt(r.parameters.zB)} m; `
      + "every figure is of the bicycle with this rider in its rear frame B (the map over the bicycle's own parameters)"
    : "";
}

async function pickRider(name) {
  showRiderMessage("");
  if (!name) { view.rider = null; syncRider(); changed(); return; }
  const bike = view.bike === "upload" ? "" : view.bike;
  const res = await call("GET", `/api/rider?name=${encodeURIComponent(name)}&bike=${encodeURIComponent(bike)}`);
  if (!res.ok) { showRiderMessage(res.data.error); syncRider(); return; }
  view.rider = { name: res.data.name, parameters: res.data.parameters, file: false };
  syncRider();
  changed();
}

async function uploadRider(file) {
  const text = await file.text();
  const res = await call("POST", `/api/rider-upload?filename=${encodeURIComponent(file.name)}`, text, "text/plain");
  $("rider-upload").value = "";
  if (!res.ok) { showRiderMessage(res.data.error); return; }
  showRiderMessage("");
  view.rider = { name: res.data.name, parameters: res.data.parameters, file: true };
  syncRider();
  changed();
}

function syncOptions() {
  $("eig-lo").value = view.eig.lo; $("eig-hi").value = view.eig.hi; $("eig-n").value = view.eig.n;
  $("map-x").value = view.map.x; $("map-y").value = view.map.y;
  for (const k of ["xlo", "xhi", "ylo", "yhi", "n", "vmax"]) $(`map-${k}`).value = view.map[k];
  $("map-n2").textContent = view.map.n;
  $("sens-by").value = view.by;
  $("rel-speed").value = view.rel.speed; $("rel-rate").value = view.rel.roll_rate;
  $("rel-duration").value = view.rel.duration;
  for (const kind of FIGURES) {
    const card = $(`card-${kind}`);
    card.classList.toggle("unavailable", !available(kind));
    if (!available(kind)) showFigureMessage(kind, `not available for the model ${view.model}`);
  }
}

function numberInput(id, apply, kinds) {
  $(id).addEventListener("change", () => {
    const x = Number($(id).value);
    if (!isFinite(x) || $(id).value.trim() === "") return;
    apply(x);
    syncOptions();
    saveState();
    for (const k of kinds) schedule(k);
  });
}

// ---- state in the address ------------------------------------------------------------------
let saveTimer = null;
function saveState() {
  clearTimeout(saveTimer);
  saveTimer = setTimeout(() => history.replaceState(null, "", "?" + stateQuery().toString()), 150);
}

function stateQuery() {
  const q = new URLSearchParams();
  q.set("model", view.model);
  q.set("bike", view.bike);
  for (const p of info.parameters) {
    const v = view.params[p.name];
    if (view.bike === "upload" || v !== view.base[p.name]) q.set(`p.${p.name}`, String(v));
  }
  q.set("eig", [view.eig.lo, view.eig.hi, view.eig.n].join(","));
  const m = view.map;
  q.set("map", [m.x, m.xlo, m.xhi, m.y, m.ylo, m.yhi, m.n, m.vmax].join(","));
  q.set("by", view.by);
  q.set("release", [view.rel.speed, view.rel.roll_rate, view.rel.duration].join(","));
  if (view.rider && view.rider.file) {
    q.set("rider", "upload");
    q.set("rider-file", view.rider.name);
    for (const [k, v] of Object.entries(view.rider.parameters)) q.set(`r.${k}`, String(v));
  } else if (view.rider) q.set("rider", view.rider.name);
  if (view.lane.set) q.set("lane", view.lane.set);
  return q;
}

function readState(q) {
  // the options of the address, each applied when it is well formed (otherwise the default)
  const nums = (key, n) => {
    const parts = (q.get(key) || "").split(",");
    return parts.length === n ? parts : null;
  };
  const e = nums("eig", 3);
  if (e && e.every((x) => isFinite(Number(x)))) view.eig = { lo: +e[0], hi: +e[1], n: parseInt(e[2], 10) };
  const m = nums("map", 8);
  const names = info.parameters.map((p) => p.name);
  if (m && names.includes(m[0]) && names.includes(m[3])) {
    view.map = { x: m[0], xlo: +m[1], xhi: +m[2], y: m[3], ylo: +m[4], yhi: +m[5], n: parseInt(m[6], 10), vmax: +m[7] };
  }
  if (["max", "weave", "capsize"].includes(q.get("by"))) view.by = q.get("by");
  const r = nums("release", 3);
  if (r && r.every((x) => isFinite(Number(x)))) view.rel = { speed: +r[0], roll_rate: +r[1], duration: +r[2] };
  for (const p of info.parameters) {
    const s = q.get(`p.${p.name}`);
    if (s !== null) view.params[p.name] = isFinite(Number(s)) && s.trim() !== "" ? Number(s) : s;
  }
  view.lane.set = q.get("lane") || "";
}

async function readRider(q) {
  // the rider of the address: a shipped one by name, an uploaded one whole (r.<name> values)
  const name = q.get("rider");
  view.rider = null;
  if (!name || !info.riders.length) return;
  if (name === "upload") {
    const parameters = {};
    for (const [k, v] of q.entries()) {
      if (k.startsWith("r.")) parameters[k.slice(2)] = v.trim() !== "" && isFinite(Number(v)) ? Number(v) : v;
    }
    view.rider = { name: q.get("rider-file") || "uploaded rider", parameters, file: true };
    return;
  }
  const res = await call("GET", `/api/rider?name=${encodeURIComponent(name)}`);
  if (res.ok) view.rider = { name: res.data.name, parameters: res.data.parameters, file: false };
  else showRiderMessage(res.data.error);
}

// ---- loading models and bicycles -----------------------------------------------------------------
function setParameterSet(data) {
  view.base = { ...data.parameters };
  view.params = { ...data.parameters };
  view.ranges = data.ranges;
}

async function loadModel(name, q) {
  info = catalogue.models.find((m) => m.name === name) || catalogue.models[0];
  view.model = info.name;
  $("model").value = view.model;
  const bikeSel = $("bike");
  bikeSel.textContent = "";
  for (const b of info.bikes) bikeSel.add(new Option(b, b));
  let bike = q && q.get("bike");
  if (bike === "upload" && q) {
    // an uploaded design is in the address whole: start from the model's first set
    const res = await call("GET", `/api/bike?model=${encodeURIComponent(view.model)}&name=${encodeURIComponent(info.bikes[0])}`);
    setParameterSet(res.data);
    bikeSel.add(new Option("uploaded file", "upload"));
    view.bike = "upload";
  } else {
    if (!info.bikes.includes(bike)) bike = info.bikes[0];
    view.bike = bike;
    const res = await call("GET", `/api/bike?model=${encodeURIComponent(view.model)}&name=${encodeURIComponent(bike)}`);
    setParameterSet(res.data);
  }
  bikeSel.value = view.bike;
  view.map.x = info.map_axes[0];
  view.map.y = info.map_axes[1];
  view.map.n = info.map_n;
  resetMapRange("x");
  resetMapRange("y");
  if (q) readState(q);
  if (q) await readRider(q);
  fillMapAxes();
  buildControls();
  syncOptions();
  syncRider();
  syncLane();
}

async function loadBike(name) {
  const res = await call("GET", `/api/bike?model=${encodeURIComponent(view.model)}&name=${encodeURIComponent(name)}`);
  if (!res.ok) { showMessage(res.data.error, "error"); return; }
  view.bike = name;
  setParameterSet(res.data);
  resetMapRange("x");
  resetMapRange("y");
  buildControls();
  syncOptions();
  changed();
}

async function uploadFile(file) {
  const text = await file.text();
  const url = `/api/upload?model=${encodeURIComponent(view.model)}&filename=${encodeURIComponent(file.name)}`;
  const res = await call("POST", url, text, "text/plain");
  $("upload").value = "";
  if (!res.ok) { showMessage(res.data.error, "error"); return; }
  setParameterSet(res.data);
  view.bike = "upload";
  view.uploadName = file.name;
  const sel = $("bike");
  let opt = Array.from(sel.options).find((o) => o.value === "upload");
  if (!opt) { opt = new Option("", "upload"); sel.add(opt); }
  opt.textContent = `uploaded: ${file.name}`;
  sel.value = "upload";
  resetMapRange("x");
  resetMapRange("y");
  buildControls();
  syncOptions();
  changed();
}

function changed() {
  saveState();
  redrawAll();
  markLaneStale();
}

// ---- downloads --------------------------------------------------------------------------------
function saveBlob(text, type, filename) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement("a");
  a.href = url; a.download = filename;
  document.body.appendChild(a); a.click(); a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

async function downloadCsv(kind) {
  // the lane change's CSV is of the solve shown (the server keeps its result)
  const body = kind === "lane" ? (laneRequest ? { ...laneRequest, format: "csv" } : null) : request(kind, { format: "csv" });
  if (!body) { showFigureMessage(kind, "solve the lane change first"); return; }
  const res = await call("POST", `/api/${kind}`, body);
  if (!res.ok) { showFigureMessage(kind, res.data.error || String(res.data)); return; }
  saveBlob(res.data, "text/csv", `${view.model}-${view.bike}-${kind}.csv`);
}

async function downloadParameters() {
  // the design as shown: with a rider, the bicycle and rider combined (the server merges them)
  const strip = (s) => s.replace(/Benchmark\.txt$|\.txt$/i, "");
  let name = view.bike === "upload" ? strip(view.uploadName || "uploaded") : view.bike;
  if (view.rider) name += "-with-" + strip(view.rider.name);
  const body = request("file", { name });
  const res = await call("POST", "/api/file", body);
  if (!res.ok) { showMessage(res.data.error, "error"); return; }
  const disposition = /filename="([^"]+)"/.exec(res.headers || "");
  saveBlob(res.data, "text/plain", disposition ? disposition[1] : "ExploredBenchmark.txt");
}

// ---- start ------------------------------------------------------------------------------------
async function start() {
  const res = await call("GET", "/api/models");
  catalogue = res.data;
  for (const m of catalogue.models) $("model").add(new Option(`${m.name}: ${m.title} (${m.dof} DOF)`, m.name));
  const q = new URLSearchParams(location.search);
  await loadModel(q.get("model") || "whipple", q);

  $("model").addEventListener("change", async () => { await loadModel($("model").value, null); changed(); });
  $("bike").addEventListener("change", () => { if ($("bike").value !== "upload") loadBike($("bike").value); });
  $("upload").addEventListener("change", () => { const f = $("upload").files[0]; if (f) uploadFile(f); });
  $("reset").addEventListener("click", () => {
    view.params = { ...view.base };
    syncControls();
    changed();
  });
  $("copy-link").addEventListener("click", async () => {
    const link = location.origin + location.pathname + "?" + stateQuery().toString();
    try { await navigator.clipboard.writeText(link); $("status").textContent = "link copied"; }
    catch (err) { prompt("Link to this view:", link); }
  });
  $("download-params").addEventListener("click", downloadParameters);
  for (const b of document.querySelectorAll("[data-png]")) {
    b.addEventListener("click", () => Plotly.downloadImage(`plot-${b.dataset.png}`,
      { format: "png", width: 1000, height: 600, filename: `${view.model}-${view.bike}-${b.dataset.png}` }));
  }
  for (const b of document.querySelectorAll("[data-csv]")) b.addEventListener("click", () => downloadCsv(b.dataset.csv));
  numberInput("eig-lo", (x) => { view.eig.lo = x; }, ["eig"]);
  numberInput("eig-hi", (x) => { view.eig.hi = x; }, ["eig"]);
  numberInput("eig-n", (x) => { view.eig.n = Math.round(x); }, ["eig"]);
  for (const k of ["xlo", "xhi", "ylo", "yhi", "vmax"]) numberInput(`map-${k}`, (x) => { view.map[k] = x; }, ["map"]);
  numberInput("map-n", (x) => { view.map.n = Math.round(x); }, ["map"]);
  for (const axis of ["x", "y"]) {
    $(`map-${axis}`).addEventListener("change", () => {
      view.map[axis] = $(`map-${axis}`).value;
      resetMapRange(axis);
      syncOptions(); saveState(); schedule("map");
    });
  }
  $("sens-by").addEventListener("change", () => { view.by = $("sens-by").value; saveState(); schedule("sensitivity"); });
  numberInput("rel-speed", (x) => { view.rel.speed = x; }, ["release"]);
  numberInput("rel-rate", (x) => { view.rel.roll_rate = x; }, ["release"]);
  numberInput("rel-duration", (x) => { view.rel.duration = x; }, ["release"]);
  $("rel-play").addEventListener("click", playRear);
  $("rider").addEventListener("change", () => { if ($("rider").value !== "upload") pickRider($("rider").value); });
  $("rider-upload").addEventListener("change", () => { const f = $("rider-upload").files[0]; if (f) uploadRider(f); });
  $("lane-set").addEventListener("change", () => { view.lane.set = $("lane-set").value; saveState(); markLaneStale(); });
  $("lane-solve").addEventListener("click", solveLane);
  saveState();
  redrawAll();
}

start().catch((err) => showMessage(`the page could not start: ${err}`, "error"));
