// The HIIRS design explorer: the design panel, the indices, the spectra, the front and the
// sensitivity, drawn as SVG here (no library). The server computes; this page only asks
// and draws. A newer change supersedes an older request: its answer is dropped.
"use strict";

const $ = (id) => document.getElementById(id);
const state = {
  setup: null,
  suspension: "hiirs",
  roadClass: null,     // "A".."H" or null (roughness of the base config)
  model: "linear",     // the HIIRS's model: "linear" or "equivalent" (hiirs.model)
  values: {},          // committed (valid) values: key -> number
  pinned: null,        // {suspension, roadClass, model, values}
  seq: 0,              // latest request number
  drawn: 0,            // number of the request last drawn
  controller: null,
  last: null,          // last evaluate answer
  front: null,         // [{design, indices}]
  passive: null,       // the passive limit's front [{network, indices}]
  latencies: [],       // input -> redraw, ms (read by the browser test)
};
window.explorer = state;

const SVG_NS = "http://www.w3.org/2000/svg";

// ---------- numbers ----------
function fmt(v) {
  if (v === null || v === undefined || !isFinite(v)) return "–";
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(3).replace("e+", "e");
  return Number(v.toPrecision(4)).toString();
}
function pct(cur, ref) {
  if (!isFinite(cur) || !isFinite(ref) || ref === 0) return null;
  return (cur - ref) / Math.abs(ref) * 100;
}

// ---------- the design in the URL ----------
function designToHash() {
  const p = new URLSearchParams();
  p.set("s", state.suspension);
  if (state.roadClass) p.set("class", state.roadClass);
  if (state.model !== state.setup.base.model) p.set("model", state.model);
  for (const f of state.setup.fields) {
    const v = state.values[f.key];
    if (v !== f.value) p.set(f.key, String(v));
  }
  if (state.pinned) {
    p.set("pin.s", state.pinned.suspension);
    if (state.pinned.roadClass) p.set("pin.class", state.pinned.roadClass);
    if (state.pinned.model !== state.setup.base.model) p.set("pin.model", state.pinned.model);
    for (const f of state.setup.fields) {
      const v = state.pinned.values[f.key];
      if (v !== f.value) p.set("pin." + f.key, String(v));
    }
  }
  history.replaceState(null, "", "#" + p.toString());
}
function designFromHash() {
  const p = new URLSearchParams(location.hash.slice(1));
  const read = (prefix) => {
    const values = {};
    for (const f of state.setup.fields) {
      const t = p.get(prefix + f.key);
      const v = t === null ? NaN : Number(t);
      values[f.key] = isFinite(v) ? v : f.value;
    }
    return values;
  };
  const names = state.setup.suspensions.map((s) => s.name);
  const models = state.setup.models.map((m) => m.name);
  const model = (t) => models.includes(t) ? t : state.setup.base.model;
  const s = p.get("s");
  state.suspension = names.includes(s) ? s : "hiirs";
  state.roadClass = p.get("class") || state.setup.base.road_class;
  state.model = model(p.get("model"));
  state.values = read("");
  if (p.get("pin.s")) {
    state.pinned = {
      suspension: names.includes(p.get("pin.s")) ? p.get("pin.s") : "hiirs",
      roadClass: p.get("pin.class") || state.setup.base.road_class,
      model: model(p.get("pin.model")),
      values: read("pin."),
    };
  }
}
function request(design) {
  const values = Object.assign({}, design.values);
  if (design.roadClass) values["road.class"] = design.roadClass;
  // The HIIRS's model travels with every design: the comparison columns and the front's
  // mark show the HIIRS by it even when the design is a TS or an ARB.
  values["hiirs.model"] = design.model;
  return { suspension: design.suspension, values };
}
function current() {
  return { suspension: state.suspension, roadClass: state.roadClass, model: state.model, values: state.values };
}

// ---------- the panel ----------
function sliderOf(f, v) {
  const t = f.log ? (Math.log(v) - Math.log(f.lower)) / (Math.log(f.upper) - Math.log(f.lower))
                  : (v - f.lower) / (f.upper - f.lower);
  return Math.round(1000 * Math.min(1, Math.max(0, t)));
}
function valueOf(f, s) {
  const t = s / 1000;
  const v = f.log ? Math.exp(Math.log(f.lower) + t * (Math.log(f.upper) - Math.log(f.lower)))
                  : f.lower + t * (f.upper - f.lower);
  return Number(v.toPrecision(4));
}
function buildPanel() {
  const box = $("fields");
  let group = null;
  for (const f of state.setup.fields) {
    if (f.group !== group) {
      group = f.group;
      const g = document.createElement("div");
      g.className = "group";
      g.textContent = group;
      box.appendChild(g);
    }
    const row = document.createElement("div");
    row.className = "field";
    row.dataset.key = f.key;
    row.title = `${f.key} (${f.unit}): ${f.meaning}`;
    const id = "f-" + f.key.replace(/\./g, "-");
    row.innerHTML = `<label for="${id}">${f.symbol} <span class="hint">${f.unit}</span></label>` +
      `<input type="range" min="0" max="1000" step="1" aria-label="${f.key} slider">` +
      `<input type="text" id="${id}" inputmode="decimal" aria-label="${f.key}">` +
      `<p class="error" hidden></p>`;
    const [slider, text] = row.querySelectorAll("input");
    slider.addEventListener("input", () => {
      const v = valueOf(f, Number(slider.value));
      text.value = String(v);
      change(f.key, v, performance.now());
    });
    text.addEventListener("change", () => {
      const t = text.value.trim();
      const v = Number(t);
      if (t === "" || !isFinite(v)) {
        // Sent as typed: the server answers with the config's own message.
        change(f.key, t, performance.now());
      } else {
        slider.value = sliderOf(f, v);
        change(f.key, v, performance.now());
      }
    });
    box.appendChild(row);
  }
  const sel = $("suspension");
  for (const s of state.setup.suspensions) sel.add(new Option(s.label, s.name));
  sel.addEventListener("change", () => { state.suspension = sel.value; syncPanel(); evaluate(performance.now()); });
  const rc = $("road-class");
  rc.add(new Option("(roughness)", ""));
  for (const c of state.setup.road_classes) rc.add(new Option(c, c));
  rc.addEventListener("change", () => { state.roadClass = rc.value || null; evaluate(performance.now()); });
  const choices = $("model-choices");
  for (const m of state.setup.models) {
    const label = document.createElement("label");
    label.title = m.hint;
    label.innerHTML = `<input type="radio" name="model" value="${m.name}"> ${m.label}`;
    label.querySelector("input").addEventListener("change", () => { state.model = m.name; syncPanel(); evaluate(performance.now()); });
    choices.appendChild(label);
  }
}
function syncPanel() {
  for (const row of document.querySelectorAll(".field")) {
    const f = state.setup.fields.find((x) => x.key === row.dataset.key);
    const [slider, text] = row.querySelectorAll("input");
    const v = state.values[f.key];
    slider.value = sliderOf(f, v);
    if (!row.classList.contains("invalid")) text.value = String(Number(v.toPrecision(6)));
    row.classList.toggle("inactive", !f.suspensions.includes(state.suspension));
  }
  $("suspension").value = state.suspension;
  $("road-class").value = state.roadClass || "";
  for (const r of document.querySelectorAll('#model input[name="model"]')) r.checked = r.value === state.model;
  $("model").disabled = state.suspension !== "hiirs";
  const m = state.setup.models.find((x) => x.name === state.model);
  $("model-hint").textContent = state.suspension === "hiirs" ? m.hint : "applies to the HIIRS only";
  $("unpin").disabled = !state.pinned;
}
function showError(key, message) {
  for (const row of document.querySelectorAll(".field")) {
    const p = row.querySelector(".error");
    const mine = row.dataset.key === key;
    if (mine) { p.textContent = message; p.hidden = false; row.classList.add("invalid"); }
  }
  if (!state.setup.fields.some((f) => f.key === key)) $("general-error").textContent = message;
}
function clearError(key) {
  const row = document.querySelector(`.field[data-key="${key}"]`);
  if (row) { row.classList.remove("invalid"); const p = row.querySelector(".error"); p.hidden = true; p.textContent = ""; }
  $("general-error").textContent = "";
}

// A change is tried first; it is kept only when the server accepts it.
function change(key, value, t0) {
  evaluate(t0, { key, value });
}

async function evaluate(t0, trial) {
  const seq = ++state.seq;
  if (state.controller) state.controller.abort();
  const controller = new AbortController();
  state.controller = controller;
  const design = current();
  design.values = Object.assign({}, state.values);
  if (trial) design.values[trial.key] = trial.value;
  const body = { current: request(design), pinned: state.pinned ? request(state.pinned) : null };
  $("status").textContent = "computing…";
  let answer;
  try {
    const r = await fetch("/api/evaluate", {
      method: "POST", headers: { "Content-Type": "application/json" },
      body: JSON.stringify(body), signal: controller.signal,
    });
    answer = { ok: r.ok, json: await r.json() };
  } catch (e) {
    if (e.name === "AbortError") return;  // superseded
    if (seq === state.seq) $("status").textContent = "server unreachable";
    return;
  }
  if (seq !== state.seq) return;  // a newer change was made: never draw a stale answer
  if (!answer.ok) {
    showError(answer.json.key, answer.json.error);
    $("status").textContent = "not computed: " + answer.json.error;
    return;
  }
  if (trial) { state.values[trial.key] = trial.value; clearError(trial.key); }
  else $("general-error").textContent = "";
  state.last = answer.json;
  draw();
  state.drawn = seq;
  document.body.dataset.drawn = String(seq);
  if (t0 !== undefined) {
    // Measured at the next frame, once the new SVG is laid out for painting.
    requestAnimationFrame(() => {
      const ms = performance.now() - t0;
      state.latencies.push(ms);
      $("status").textContent = `redrawn in ${ms.toFixed(0)} ms`;
    });
  }
  syncPanel();
  designToHash();
}

// ---------- indices ----------
function drawIndices() {
  const info = Object.fromEntries(state.setup.indices.map((i) => [i.key, i]));
  const cur = state.last.current;
  const mine = cur.indices[cur.suspension];
  const label = (n) => state.setup.suspensions.find((s) => s.name === n).label;
  const named = (res) => label(res.suspension) + (res.suspension === "hiirs" ? ", " + modelName(res) : "");
  const cols = [["TS", cur.indices.ts], ["ARB", cur.indices.arb]];
  if (state.last.pinned) cols.push([`pinned (${named(state.last.pinned)})`, state.last.pinned.indices[state.last.pinned.suspension]]);
  let head = `<tr><th>index</th><th id="current-model">this design (${named(cur)})</th>`;
  for (const [name] of cols) head += `<th>${name}</th><th>Δ vs ${name.split(" ")[0]}</th>`;
  $("indices").tHead.innerHTML = head + "</tr>";
  let rows = "";
  for (const key of state.setup.index_rows) {
    const i = info[key];
    rows += `<tr data-index="${key}"><td>${i.label}</td><td class="value">${fmt(mine[key])}</td>`;
    for (const [, ref] of cols) {
      const d = pct(mine[key], ref[key]);
      const better = d === null ? "" : ((i.maximised ? d > 0 : d < 0) ? "better" : (d === 0 ? "" : "worse"));
      rows += `<td>${fmt(ref[key])}</td><td class="${better}">${d === null ? "–" : (d > 0 ? "+" : "") + d.toFixed(1) + " %"}</td>`;
    }
    rows += "</tr>";
  }
  $("indices").tBodies[0].innerHTML = rows;
  $("pin-note").hidden = !!state.last.pinned;
}

// The model a HIIRS result was computed by, as the table's headers name it.
function modelName(res) {
  return res.model === "equivalent" ? `equivalent-linear, ${res.model_iterations} iterations` : "linear";
}

// ---------- charts ----------
function ticksLog(lo, hi) {
  const out = [];
  for (let k = Math.floor(Math.log10(lo)); k <= Math.ceil(Math.log10(hi)); k++) {
    const v = Math.pow(10, k);
    if (v >= lo * 0.999 && v <= hi * 1.001) out.push(v);
  }
  return out;
}
function ticksLinear(lo, hi) {
  const step0 = (hi - lo) / 5;
  const mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0) || step0;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Number(v.toPrecision(12)));
  return out;
}
function extent(arrays, log) {
  let lo = Infinity, hi = -Infinity;
  for (const a of arrays) for (const v of a) {
    if (!isFinite(v) || (log && v <= 0)) continue;
    if (v < lo) lo = v;
    if (v > hi) hi = v;
  }
  if (!isFinite(lo)) return [1, 10];
  if (log) {
    // At most eight decades below the peak: the PSDs fall steeply beyond the band of interest.
    lo = Math.max(lo, hi * 1e-8);
    if (hi / lo < 10) { lo /= 3; hi *= 3; }
  } else if (hi === lo) { lo -= 1; hi += 1; }
  return [lo, hi];
}
function tickText(v, log) {
  if (log) { const k = Math.round(Math.log10(v)); return k === 0 ? "1" : k === 1 ? "10" : "1e" + k; }
  return fmt(v);
}
// A line chart: series [{x, y, color, dash, name}].
function lineChart(spec) {
  const W = 420, H = 270, L = 58, R = 10, T = 34, B = 38;
  const logx = spec.logx !== false, logy = spec.logy !== false;
  const [x0, x1] = extent(spec.series.map((s) => s.x), logx);
  const [y0, y1] = extent(spec.series.map((s) => s.y), logy);
  const fx = (v) => L + (W - L - R) * (logx ? Math.log(v / x0) / Math.log(x1 / x0) : (v - x0) / (x1 - x0));
  const fy = (v) => H - B - (H - T - B) * (logy ? Math.log(v / y0) / Math.log(y1 / y0) : (v - y0) / (y1 - y0));
  let g = "";
  for (const t of (logx ? ticksLog(x0, x1) : ticksLinear(x0, x1))) {
    const x = fx(t).toFixed(1);
    g += `<line class="grid" x1="${x}" x2="${x}" y1="${T}" y2="${H - B}"/><text x="${x}" y="${H - B + 14}" text-anchor="middle">${tickText(t, logx)}</text>`;
  }
  for (const t of (logy ? ticksLog(y0, y1) : ticksLinear(y0, y1))) {
    const y = fy(t).toFixed(1);
    g += `<line class="grid" x1="${L}" x2="${W - R}" y1="${y}" y2="${y}"/><text x="${L - 4}" y="${y}" dy="4" text-anchor="end">${tickText(t, logy)}</text>`;
  }
  let lines = "", legend = "", lx = L + 8;
  spec.series.forEach((s) => {
    let d = "";
    for (let k = 0; k < s.x.length; k++) {
      const v = s.y[k];
      if (!isFinite(v) || (logy && v <= 0)) continue;
      const y = Math.min(H - B, Math.max(T, fy(v)));
      d += (d ? "L" : "M") + fx(s.x[k]).toFixed(1) + " " + y.toFixed(1);
    }
    const dash = s.dash ? ` stroke-dasharray="${s.dash}"` : "";
    lines += `<path class="series" data-series="${s.name}" d="${d}" fill="none" stroke="${s.color}" stroke-width="1.6"${dash}/>`;
    legend += `<line x1="${lx}" x2="${lx + 18}" y1="${T - 9}" y2="${T - 9}" stroke="${s.color}" stroke-width="2"${dash}/><text x="${lx + 22}" y="${T - 5}">${s.name}</text>`;
    lx += 30 + 6 * s.name.length;  // about 6 px a character at 11 px
  });
  return `<svg xmlns="${SVG_NS}" viewBox="0 0 ${W} ${H}" role="img" aria-label="${spec.title}">` +
    `<text x="${L}" y="12" font-weight="600">${spec.title}</text>` + g +
    `<rect class="axis" x="${L}" y="${T}" width="${W - L - R}" height="${H - T - B}"/>` + lines + legend +
    `<text x="${(L + W - R) / 2}" y="${H - 6}" text-anchor="middle">${spec.xlabel}</text>` +
    `<text transform="translate(12 ${(T + H - B) / 2}) rotate(-90)" text-anchor="middle">${spec.ylabel}</text></svg>`;
}
function plotBox(id, svg, name, container = "plots") {
  let box = document.getElementById(id);
  if (!box) {
    box = document.createElement("div");
    box.className = "plot";
    box.id = id;
    $(container).appendChild(box);
  }
  box.innerHTML = svg + `<button class="download" type="button">SVG</button>`;
  box.querySelector(".download").onclick = () => download(name + ".svg", box.querySelector("svg").outerHTML, "image/svg+xml");
}
const PLOTS = [
  ["plot-bounce", "bounce acceleration PSD", "(m/s²)²/Hz", (s) => [["", s.bounce_acceleration]]],
  ["plot-roll", "roll acceleration PSD", "(rad/s²)²/Hz", (s) => [["", s.roll_acceleration]]],
  ["plot-tire", "tire load PSD (L, R: left, right)", "N²/Hz", (s) => [[" L", s.tire_load_left], [" R", s.tire_load_right]]],
  ["plot-flow", "motor flow PSD (L, R: left, right)", "(m³/s)²/Hz", (s) => [[" L", s.motor_flow_left], [" R", s.motor_flow_right]]],
];
function drawPlots() {
  const cur = state.last.current, pin = state.last.pinned;
  // The equivalent-linear motor sees the rectified flow, which has no linear spectrum (its
  // rms is in J3): the page says so rather than drawing nothing.
  const rectified = (res) => res && res.model === "equivalent";
  for (const [id, title0, unit, pick] of PLOTS) {
    const series = [];
    const flow = id === "plot-flow";
    const title = flow && (rectified(cur) || rectified(pin)) ? "motor flow PSD (L, R; equivalent: rectified, none)" : title0;
    const add = (res, name, color, dash) => {
      if (flow && rectified(res)) return;
      pick(res.spectra).forEach(([side, y], n) => {
        series.push({ x: res.spectra.frequency, y, color, dash: n ? (dash ? "2 3" : "5 2") : dash, name: name + side });
      });
    };
    add(cur, "current", "#1f5fbf", "");
    if (pin) add(pin, "pinned", "#c0392b", "6 3");
    plotBox(id, lineChart({ title, xlabel: "frequency, Hz", ylabel: unit, series }), id.slice(5));
  }
  // The equivalent-linear struts share the motor: one impedance per mode (bounce, roll).
  const z = [];
  const addZ = (res, name, color, dash) => {
    const i = res.impedance, modal = !!i.roll_magnitude;
    z.push({ x: i.frequency, y: i.magnitude, color, dash, name: name + (modal ? " b" : "") });
    if (modal) z.push({ x: i.frequency, y: i.roll_magnitude, color, dash: dash ? "2 3" : "5 2", name: name + " r" });
  };
  addZ(cur, "current", "#1f5fbf", "");
  if (pin) addZ(pin, "pinned", "#c0392b", "6 3");
  const modes = z.length > (pin ? 2 : 1) ? " (b, r: bounce, roll)" : "";
  plotBox("plot-impedance", lineChart({ title: "strut impedance |F/v|" + modes, xlabel: "frequency, Hz", ylabel: "N·s/m", series: z }), "impedance");
}
// ---------- cornering ----------
function drawCornering() {
  const cur = state.last.current, pin = state.last.pinned;
  const f = cur.cornering.figures;
  $("cornering-figures").textContent =
    `roll gradient ${fmt(f.roll_gradient)} deg/g · steady roll ${fmt(f.steady_roll)}° · peak ${fmt(f.peak_roll)}° ` +
    `(overshoot ${fmt(100 * f.overshoot)} %) · settles in ${fmt(f.settling_time)} s · peak roll rate ${fmt(f.peak_roll_rate)} °/s · ` +
    `load transfer ratio ${fmt(f.load_transfer_ratio)} · sine steer peak ${fmt(f.sine_peak_gain)} deg/g at ${fmt(f.sine_peak_frequency)} Hz`;
  const step = [], sine = [];
  const add = (res, name, color, dash) => {
    step.push({ x: res.cornering.time, y: res.cornering.roll, color, dash, name });
    sine.push({ x: res.cornering.frequency, y: res.cornering.gain, color, dash, name });
  };
  add(cur, "current", "#1f5fbf", "");
  if (pin) add(pin, "pinned", "#c0392b", "6 3");
  plotBox("plot-step-steer", lineChart({ title: "step steer: roll angle", xlabel: "time from the step, s", ylabel: "deg", logx: false, logy: false, series: step }), "step-steer", "cornering-plots");
  plotBox("plot-sine-steer", lineChart({ title: "sine steer: roll per lateral acceleration", xlabel: "frequency, Hz", ylabel: "deg/g", logy: false, series: sine }), "sine-steer", "cornering-plots");
}
function draw() {
  drawIndices();
  drawPlots();
  drawCornering();
  if (state.front) drawFront();
}

// ---------- downloads ----------
function download(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement("a");
  a.href = url; a.download = name;
  document.body.appendChild(a); a.click(); a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
async function exportToml() {
  const r = await fetch("/api/export", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(request(current())) });
  const text = await r.text();
  if (!r.ok) { $("status").textContent = JSON.parse(text).error; return; }
  download("design.toml", text, "application/toml");
}

// ---------- the front ----------
function colour(t) {
  // A perceptually ordered blue → green → yellow ramp (viridis-like), t in [0, 1].
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const u = Math.min(1, Math.max(0, t)) * (stops.length - 1), k = Math.min(stops.length - 2, Math.floor(u)), f = u - k;
  const c = stops[k].map((a, i) => Math.round(a + f * (stops[k + 1][i] - a)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}
function drawFront() {
  const pts = state.front;
  const W = 420, H = 300, L = 58, R = 60, T = 14, B = 38;
  const xs = pts.map((p) => p.indices.ride_comfort), ys = pts.map((p) => p.indices.road_holding), cs = pts.map((p) => p.indices.harvested_power);
  const lim = (state.passive || []).map((p) => [p.indices.ride_comfort, p.indices.road_holding]).sort((a, b) => a[1] - b[1]);
  const [x0, x1] = extent([xs, lim.map((p) => p[0])], false), [y0, y1] = extent([ys, lim.map((p) => p[1])], false);
  const c0 = Math.min(...cs), c1 = Math.max(...cs);
  const pad = (a, b) => [a - 0.05 * (b - a || 1), b + 0.05 * (b - a || 1)];
  const [X0, X1] = pad(x0, x1), [Y0, Y1] = pad(y0, y1);
  const fx = (v) => L + (W - L - R) * (v - X0) / (X1 - X0), fy = (v) => H - B - (H - T - B) * (v - Y0) / (Y1 - Y0);
  let g = "";
  for (const t of ticksLinear(X0, X1)) g += `<line class="grid" x1="${fx(t)}" x2="${fx(t)}" y1="${T}" y2="${H - B}"/><text x="${fx(t)}" y="${H - B + 14}" text-anchor="middle">${fmt(t)}</text>`;
  for (const t of ticksLinear(Y0, Y1)) g += `<line class="grid" x1="${L}" x2="${W - R}" y1="${fy(t)}" y2="${fy(t)}"/><text x="${L - 4}" y="${fy(t)}" dy="4" text-anchor="end">${fmt(t)}</text>`;
  let dots = "";
  pts.forEach((p, i) => {
    dots += `<circle class="point" data-i="${i}" cx="${fx(xs[i]).toFixed(1)}" cy="${fy(ys[i]).toFixed(1)}" r="4.5" fill="${colour((cs[i] - c0) / (c1 - c0 || 1))}"><title>J1 ${fmt(xs[i])} · J2 ${fmt(ys[i])} · J3 ${fmt(cs[i])}</title></circle>`;
  });
  let limit = "";
  if (lim.length) {
    limit = `<path class="passive-limit" d="${lim.map((p, i) => (i ? "L" : "M") + fx(p[0]).toFixed(1) + " " + fy(p[1]).toFixed(1)).join("")}" fill="none" stroke="#555" stroke-width="1.5" stroke-dasharray="5 3"/>` +
      `<text x="${fx(lim[lim.length - 1][0]) + 4}" y="${fy(lim[lim.length - 1][1])}" fill="#555">passive limit</text>`;
  }
  let mark = "";
  const cur = state.last && state.last.current.indices.hiirs;
  if (cur && cur.ride_comfort >= X0 && cur.ride_comfort <= X1 && cur.road_holding >= Y0 && cur.road_holding <= Y1) {
    const x = fx(cur.ride_comfort), y = fy(cur.road_holding);
    mark = `<path d="M${x - 6} ${y}H${x + 6}M${x} ${y - 6}V${y + 6}" stroke="#c0392b" stroke-width="2"/>`;
  }
  let bar = "";
  for (let k = 0; k < 20; k++) bar += `<rect x="${W - R + 14}" y="${T + (H - T - B) * (1 - (k + 1) / 20)}" width="12" height="${(H - T - B) / 20 + 0.5}" fill="${colour((k + 0.5) / 20)}"/>`;
  bar += `<text x="${W - R + 30}" y="${T + 8}">${fmt(c1)}</text><text x="${W - R + 30}" y="${H - B}">${fmt(c0)}</text><text x="${W - R + 14}" y="${H - B + 14}">J3, W</text>`;
  const svg = `<svg xmlns="${SVG_NS}" viewBox="0 0 ${W} ${H}" role="img" aria-label="front">` + g +
    `<rect class="axis" x="${L}" y="${T}" width="${W - L - R}" height="${H - T - B}"/>` + limit + dots + mark + bar +
    `<text x="${(L + W - R) / 2}" y="${H - 6}" text-anchor="middle">J1 ride comfort, m/s²</text>` +
    `<text transform="translate(12 ${(T + H - B) / 2}) rotate(-90)" text-anchor="middle">J2 road holding, N</text></svg>`;
  const box = $("front-plot");
  box.innerHTML = svg + `<button class="download" type="button">SVG</button>`;
  box.querySelector(".download").onclick = () => download("front.svg", box.querySelector("svg").outerHTML, "image/svg+xml");
  box.querySelectorAll("circle.point").forEach((c) => c.addEventListener("click", () => loadPoint(pts[Number(c.dataset.i)])));
}
function loadPoint(p) {
  for (const [k, v] of Object.entries(p.design)) {
    if (k in state.values) state.values[k] = v;
  }
  state.suspension = "hiirs";
  for (const k of Object.keys(p.design)) clearError(k);
  syncPanel();
  evaluate(performance.now());
}

// ---------- background jobs ----------
const jobs = {};
async function startJob(kind, body, onDone) {
  const run = $("run-" + kind), cancel = $("cancel-" + kind), bar = $(kind + "-progress"), status = $(kind + "-status");
  const r = await fetch("/api/jobs/" + kind, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  const j = await r.json();
  if (!r.ok) { status.textContent = j.error; return; }
  jobs[kind] = j.id;
  run.disabled = true; cancel.disabled = false;
  const poll = async () => {
    let s;
    try { s = await (await fetch("/api/jobs/" + j.id)).json(); } catch (e) { status.textContent = "server unreachable"; run.disabled = false; return; }
    bar.style.width = (s.total ? 100 * s.done / s.total : 0) + "%";
    status.textContent = `${s.stage}: ${s.done}/${s.total} ${s.status}`;
    if (s.state === "running") { setTimeout(poll, 200); return; }
    run.disabled = false; cancel.disabled = true; delete jobs[kind];
    if (s.state === "done") { bar.style.width = "100%"; onDone(s.result); }
    else status.textContent = s.state + ": " + (s.error || "");
  };
  poll();
}
function cancelJob(kind) {
  if (jobs[kind]) fetch("/api/jobs/" + jobs[kind], { method: "DELETE" });
}
function runFront() {
  startJob("front", {
    design: request(Object.assign(current(), { suspension: "hiirs" })),
    population: Number($("population").value), generations: Number($("generations").value),
  }, (result) => {
    state.front = result.front;
    $("front-status").textContent = `${result.front.length} designs, hypervolume ${fmt(result.hypervolume)}; click a point to load it`;
    drawFront();
  });
}
function runPassive() {
  startJob("passive", { design: request(current()) }, (result) => {
    state.passive = result.front;
    $("passive-status").textContent = `passive limit: ${result.front.length} networks (${result.family}, ${result.branches} branches); designs left of the dashed line beat every passive strut`;
    if (!state.front) state.front = [];
    drawFront();
  });
}
function runMorris() {
  startJob("morris", { design: request(current()), trajectories: Number($("trajectories").value) }, drawMorris);
}
function drawMorris(result) {
  const sym = (k) => (state.setup.fields.find((f) => f.key === k) || { symbol: k }).symbol;
  const objectives = state.setup.indices.map((i) => i.key).filter((k) => k in result.results);
  const names = result.parameters;
  const W = 420, rowH = 14, L = 70, T = 20;
  const H = T + objectives.length * (names.length * rowH + 26);
  const colours = { ride_comfort: "#1f5fbf", road_holding: "#c0392b", harvested_power: "#1b7f3b" };
  let g = "", y = T;
  for (const o of objectives) {
    const share = result.results[o].share;
    const info = state.setup.indices.find((i) => i.key === o);
    g += `<text x="4" y="${y + 10}" font-weight="600">${info ? info.label : o}</text>`;
    y += 16;
    names.forEach((n, i) => {
      const w = (W - L - 50) * share[i];
      g += `<text x="${L - 4}" y="${y + 10}" text-anchor="end">${sym(n)}</text><rect class="bar" x="${L}" y="${y + 1}" width="${w.toFixed(1)}" height="${rowH - 3}" fill="${colours[o] || "#555"}"/><text x="${L + w + 4}" y="${y + 10}">${(100 * share[i]).toFixed(1)} %</text>`;
      y += rowH;
    });
    y += 10;
  }
  const svg = `<svg xmlns="${SVG_NS}" viewBox="0 0 ${W} ${H}" role="img" aria-label="sensitivity">${g}</svg>`;
  const box = $("morris-plot");
  box.innerHTML = svg + `<button class="download" type="button">SVG</button>`;
  box.querySelector(".download").onclick = () => download("sensitivity.svg", box.querySelector("svg").outerHTML, "image/svg+xml");
  $("morris-status").textContent = `${result.evaluations} evaluations, ${result.trajectories} trajectories (share of μ*)`;
}
async function loadFrontFile(id) {
  const r = await fetch("/api/fronts/" + id);
  const j = await r.json();
  if (!r.ok) { $("front-status").textContent = j.error; return; }
  state.front = j.front;
  $("front-status").textContent = `${j.front.length} designs from ${j.name}; click a point to load it`;
  drawFront();
}

// ---------- start ----------
async function start() {
  state.setup = await (await fetch("/api/setup")).json();
  designFromHash();
  buildPanel();
  syncPanel();
  $("pin").onclick = () => { state.pinned = JSON.parse(JSON.stringify(current())); evaluate(performance.now()); };
  $("unpin").onclick = () => { state.pinned = null; evaluate(performance.now()); };
  $("reset").onclick = () => {
    for (const f of state.setup.fields) { state.values[f.key] = f.value; clearError(f.key); }
    state.roadClass = state.setup.base.road_class; state.model = state.setup.base.model; syncPanel(); evaluate(performance.now());
  };
  $("export").onclick = exportToml;
  $("run-front").onclick = runFront;
  $("cancel-front").onclick = () => cancelJob("front");
  $("run-morris").onclick = runMorris;
  $("run-passive").onclick = runPassive;
  $("cancel-morris").onclick = () => cancelJob("morris");
  const files = $("front-files");
  for (const f of state.setup.fronts) files.add(new Option(`${f.name} (${f.points})`, String(f.id)));
  files.onchange = () => { if (files.value !== "") loadFrontFile(files.value); };
  window.addEventListener("pagehide", () => {
    for (const id of Object.values(jobs)) fetch("/api/jobs/" + id, { method: "DELETE", keepalive: true });
  });
  await evaluate();
  if (state.setup.fronts.length) { files.value = "0"; loadFrontFile(0); }
}
start();
