// The swarmsweep web view: one page for live runs and replays. Events come from /events (SSE,
// monitor/view_json.hpp gives their shapes); replay controls go to POST /api/control.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const $ = (id) => document.getElementById(id);
const ALIVE = 1, SAMPLING = 2, BROADCAST = 4;
const page = { maxAltitude: 2.0, header: null, mode: null, cells: [], series: [], replay: null, dragging: false, finished: false,
  real: new Set() };

function el(tag, attrs, parent) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

// A viridis-like ramp, t in [0, 1].
function ramp(t) {
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  t = Math.min(1, Math.max(0, t)) * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(t)), f = t - i;
  const c = stops[i].map((a, k) => Math.round(a + f * (stops[i + 1][k] - a)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

function heatColour(visits, max) {
  if (visits <= 0) return "#263238";
  const t = Math.min(1, visits / Math.max(1, max));
  const r = Math.round(183 + t * (255 - 183)), g = Math.round(28 + t * (235 - 28)), b = Math.round(28 + t * (59 - 28));
  return `rgb(${r},${g},${b})`;
}

function setupVehicles(msg) {
  page.mode = "vehicles";
  $("mode").textContent = "vehicles";
  $("mode").className = "badge live";
  $("run").textContent = `${msg.agents} real vehicles`;
  $("arena").style.display = "none";
  $("vehicles-view").hidden = false;
}

// The table of real vehicles and their hierarchy (a vehicle silent for 3 s is shown as such).
function vehicles(msg) {
  const body = $("vehicles").tBodies[0];
  body.replaceChildren();
  let live = 0;
  for (const v of msg.vehicles) {
    const tr = document.createElement("tr");
    const silent = !v.heard || v.silent_s > 3;
    if (!silent) live++;
    tr.className = silent ? "silent" : "";
    tr.dataset.id = v.id;
    const link = !v.heard ? "never heard" : v.silent_s > 3 ? `silent ${v.silent_s.toFixed(0)} s`
      : v.heartbeat_age_s < 0 ? "no heartbeat" : v.heartbeat_age_s > 1.5 ? `heartbeat ${v.heartbeat_age_s.toFixed(1)} s ago` : "ok";
    const cells = v.heard ? [v.id, v.phase, `${v.autopilot} ${v.in_control_mode ? "(in control)" : `mode ${v.custom_mode}`}`,
      v.armed ? "yes" : "no", v.altitude == null ? "–" : `${v.altitude.toFixed(2)} m`, link, v.sampling ? "on" : "off",
      v.step, v.parent >= 0 ? v.parent : "–"] : [v.id, "–", "–", "–", "–", link, "–", "–", "–"];
    for (const c of cells) {
      const td = document.createElement("td");
      td.textContent = c;
      tr.appendChild(td);
    }
    body.appendChild(tr);
  }
  $("live").textContent = `${live} / ${msg.vehicles.length}`;
  $("uavs").dataset.live = live;
  // Hierarchy: roots are vehicles without a heard parent.
  const heard = msg.vehicles.filter((v) => v.heard);
  const children = new Map();
  for (const v of heard) {
    const p = heard.some((w) => w.id === v.parent) ? v.parent : -1;
    if (!children.has(p)) children.set(p, []);
    children.get(p).push(v.id);
  }
  const tree = (parent, depth) => {
    const ul = document.createElement("ul");
    for (const id of children.get(parent) || []) {
      const li = document.createElement("li");
      li.textContent = `UAV ${id}`;
      if (depth < 64) li.appendChild(tree(id, depth + 1));
      ul.appendChild(li);
    }
    return ul;
  };
  $("hierarchy").replaceChildren(...tree(-1, 0).children);
}

function setup(msg) {
  if (msg.mode === "vehicles") return setupVehicles(msg);
  page.mode = msg.mode;
  page.header = msg.header;
  const h = msg.header, g = h.grid;
  $("mode").textContent = msg.mode;
  $("mode").className = "badge " + msg.mode;
  $("run").textContent = `${h.approach}, seed ${h.seed}, ${h.agents} UAVs`;
  const xs = h.arena.map((v) => v[0]), ys = h.arena.map((v) => v[1]);
  const pad = 6;  // room for UAVs just outside the arena
  const minx = Math.min(...xs) - pad, maxx = Math.max(...xs) + pad, miny = Math.min(...ys) - pad, maxy = Math.max(...ys) + pad;
  $("arena").setAttribute("viewBox", `${minx} ${-maxy} ${maxx - minx} ${maxy - miny}`);
  $("outline").setAttribute("points", h.arena.map((v) => v.join(",")).join(" "));
  const heat = $("heat");
  heat.replaceChildren();
  page.cells = [];
  for (let iy = 0; iy < g.ny; iy++) {
    for (let ix = 0; ix < g.nx; ix++) {
      const k = iy * g.nx + ix;
      if (!g.inside[k]) { page.cells.push(null); continue; }
      page.cells.push(el("rect", { x: g.origin[0] + ix * g.cell_m, y: g.origin[1] + iy * g.cell_m,
        width: g.cell_m * 1.02, height: g.cell_m * 1.02, fill: heatColour(0, 1) }, heat));
    }
  }
  setupReal(h.real_vehicles || []);
  page.series = [];
  if (msg.mode === "replay") {
    page.series = msg.coverage;
    $("controls").hidden = false;
    const tl = $("timeline");
    tl.min = msg.first_step;
    tl.max = msg.last_step;
    showMetrics(msg.metrics);
  }
  drawChart(0);
}

// Hardware in the loop: one row per real vehicle (id, link, sampling, why it left the run).
function setupReal(ids) {
  page.real = new Set(ids);
  $("real-panel").hidden = !ids.length;
  const body = $("real").tBodies[0];
  body.replaceChildren();
  for (const id of ids) {
    const tr = document.createElement("tr");
    tr.dataset.id = id;
    for (const c of [id, "–", "–", ""]) {
      const td = document.createElement("td");
      td.textContent = c;
      tr.appendChild(td);
    }
    body.appendChild(tr);
  }
}

// Link: the telemetry age (green < 300 ms, amber < 1000 ms, red above); a recording has none.
function showReal(uavs) {
  for (const tr of $("real").tBodies[0].rows) {
    const u = uavs[Number(tr.dataset.id)];
    if (!u) continue;
    const alive = u[4] & ALIVE, ms = u[7] ?? -1;
    const [link, sampling] = [tr.cells[1], tr.cells[2]];
    link.textContent = !alive ? "lost" : page.mode === "replay" || ms < 0 ? "–" : `${ms} ms`;
    link.className = !alive ? "bad" : page.mode === "replay" || ms < 0 ? "" : ms < 300 ? "ok" : ms < 1000 ? "slow" : "bad";
    link.dataset.ms = ms;
    sampling.textContent = alive && u[4] & SAMPLING ? "yes" : "no";
  }
}

function state(s) {
  $("step").textContent = s.step;
  $("time").textContent = s.t.toFixed(1) + " s";
  $("covered").textContent = (100 * s.covered).toFixed(1) + " %";
  $("covered").dataset.value = s.covered;
  $("sps").textContent = page.mode === "replay" ? "replay" : s.sps;
  $("live").textContent = `${s.live} / ${s.total}`;
  if (page.mode === "live") {
    const last = page.series[page.series.length - 1];
    if (!last || s.t > last[0]) page.series.push([s.t, s.covered]);
    // A long run: keep the chart at most 2000 points by halving its resolution.
    if (page.series.length > 2000) page.series = page.series.filter((_, i) => i % 2 === 0 || i === page.series.length - 1);
  }
  drawUavs(s.uavs);
  showReal(s.uavs);
  drawChart(s.t);
  if (page.mode === "replay" && !page.dragging) {
    $("timeline").value = s.step;
    $("timeline-step").textContent = `step ${s.step}`;
  }
}

function drawUavs(uavs) {
  const group = $("uavs"), links = $("links"), rings = $("rings"), failed = $("failed");
  group.replaceChildren();
  links.replaceChildren();
  failed.replaceChildren();
  let live = 0;
  // The altitude scale grows to the highest UAV seen (SoNS flies its non-sampling nodes higher).
  for (const u of uavs) if (u[4] & ALIVE) page.maxAltitude = Math.max(page.maxAltitude, u[2]);
  $("alt-scale").textContent = `0–${page.maxAltitude.toFixed(1)} m`;
  const top = page.maxAltitude;
  uavs.forEach((u, id) => {
    const [x, y, z, yaw, flags, range, parent] = u;
    const real = page.real.has(id);
    if (!(flags & ALIVE)) {
      const g = el("g", { class: "failed-uav" + (real ? " real" : ""), transform: `translate(${x},${y})` }, failed);
      el("line", { x1: -0.7, y1: -0.7, x2: 0.7, y2: 0.7 }, g);
      el("line", { x1: -0.7, y1: 0.7, x2: 0.7, y2: -0.7 }, g);
      if (real) label(id, g);
      return;
    }
    live++;
    if (parent >= 0 && parent < uavs.length && (uavs[parent][4] & ALIVE)) {
      el("line", { class: "link", x1: uavs[parent][0], y1: uavs[parent][1], x2: x, y2: y }, links);
    }
    if (flags & BROADCAST && range > 0 && rings.childElementCount < 200) {  // timers lag in hidden tabs
      const ring = el("circle", { class: "ring", cx: x, cy: y, r: range }, rings);
      setTimeout(() => ring.remove(), 500);
    }
    const g = el("g", { class: "uav" + (flags & SAMPLING ? " sampling" : "") + (real ? " real" : ""), "data-id": id,
      transform: `translate(${x},${y})` }, group);
    if (real) el("rect", { x: -1.1, y: -1.1, width: 2.2, height: 2.2 }, g);  // a real vehicle: a square behind
    const s = 0.35 + 0.25 * Math.min(1, z / top);
    el("polygon", { points: `${1.6 * s},0 ${-s},${s} ${-0.5 * s},0 ${-s},${-s}`, fill: ramp(z / top),
      transform: `rotate(${(yaw * 180) / Math.PI})` }, g);
    if (real) label(id, g);
  });
  group.dataset.live = live;
}

// A real vehicle's id beside it (upright: the world group is flipped).
function label(id, parent) {
  el("text", { x: 1.3, y: -1.3, transform: "scale(1,-1)" }, parent).textContent = id;
}

function heatmap(h) {
  let max = 1;
  for (const v of h.visits) if (v > max) max = v;
  h.visits.forEach((v, k) => {
    const cell = page.cells[k];
    if (cell) cell.setAttribute("fill", heatColour(v, max));
  });
}

function drawChart(now) {
  const c = $("chart"), ctx = c.getContext("2d");
  const w = c.width, h = c.height, m = 28;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = "#555";
  ctx.fillStyle = "#8a9099";
  ctx.font = "11px sans-serif";
  ctx.strokeRect(m, 4, w - m - 4, h - m);
  ctx.fillText("100%", 0, 12);
  ctx.fillText("0", 14, h - m + 4);
  const series = page.series;
  if (!series.length) return;
  const tmax = Math.max(series[series.length - 1][0], now, 1e-9);
  ctx.fillText(`${tmax.toFixed(0)} s`, w - 40, h - 10);
  const X = (t) => m + ((w - m - 4) * t) / tmax, Y = (f) => 4 + (h - m) * (1 - f);
  ctx.strokeStyle = "#4fc3f7";
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  series.forEach(([t, f], i) => (i ? ctx.lineTo(X(t), Y(f)) : ctx.moveTo(X(t), Y(f))));
  ctx.stroke();
  if (page.mode === "replay") {
    ctx.strokeStyle = "#ffd54f";
    ctx.beginPath();
    ctx.moveTo(X(now), 4);
    ctx.lineTo(X(now), h - m + 4);
    ctx.stroke();
  }
}

function showMetrics(m) {
  if (!m || !Object.keys(m).length) return;
  const rows = [["approach", m.approach], ["seed", m.seed], ["completed", m.completed],
    ["CCT", m.cct_s != null ? `${m.cct_s.toFixed(1)} s` : "–"], ["TCU", m.tcu?.toFixed(3)], ["LCU", m.lcu?.toFixed(3)],
    ["covered", m.covered_fraction != null ? (100 * m.covered_fraction).toFixed(1) + " %" : "–"],
    ["failed UAVs", (m.failed_agents || []).map((f) => f.id).join(", ") || "none"]];
  const t = $("metrics");
  t.replaceChildren();
  for (const [k, v] of rows) {
    const tr = document.createElement("tr");
    const th = document.createElement("th"), td = document.createElement("td");
    th.textContent = k;
    td.textContent = v ?? "–";
    tr.append(th, td);
    t.appendChild(tr);
  }
  if (m.covered_fraction != null) t.dataset.covered = m.covered_fraction;
  // A real vehicle that left the run: why, in its row.
  for (const v of m.hil?.vehicles || []) {
    const tr = [...$("real").tBodies[0].rows].find((r) => Number(r.dataset.id) === v.id);
    if (tr && v.left) {
      tr.cells[3].textContent = v.left.reason;
      tr.cells[3].title = `step ${v.left.step}`;
    }
  }
}

function replayStatus(r) {
  page.replay = r;
  $("play").textContent = r.playing ? "pause" : "play";
  $("speed").value = String(r.speed);
}

function control(body) {
  return fetch("/api/control", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) })
    .then((r) => r.json()).then(replayStatus);
}

function connect() {
  const es = new EventSource("/events");
  const on = (kind, f) => es.addEventListener(kind, (e) => f(JSON.parse(e.data)));
  on("setup", setup);
  on("state", (s) => page.header && state(s));
  on("heatmap", (h) => page.header && heatmap(h));
  on("replay", replayStatus);
  on("vehicles", vehicles);
  on("end", (m) => {
    page.finished = true;
    showMetrics(m);
    $("mode").textContent = "finished";
    $("mode").className = "badge finished";
    $("connection").textContent = "run over";
    es.close();
  });
  es.onopen = () => ($("connection").textContent = "connected");
  es.onerror = () => { if (!page.finished) $("connection").textContent = "reconnecting…"; };
}

$("play").addEventListener("click", () => control({ play: !(page.replay && page.replay.playing) }));
$("speed").addEventListener("change", (e) => control({ speed: Number(e.target.value) }));
$("timeline").addEventListener("input", (e) => {
  page.dragging = true;
  $("timeline-step").textContent = `step ${e.target.value}`;
});
$("timeline").addEventListener("change", (e) => {
  page.dragging = false;
  control({ seek: Number(e.target.value) });
});
connect();
