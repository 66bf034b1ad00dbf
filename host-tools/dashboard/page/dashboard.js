// The dashboard page: choose and check a test (the server reads it with `rths run`'s readers),
// run it, stream its ticks (server-sent events) into uPlot plots and the structure's drawing,
// and show the report at the end. Everything it knows comes from the server's API
// (host-tools/dashboard/dashboard_server.hpp); no computation of the test happens here.
"use strict";

const STATE_NAMES = ["running", "tripped", "boot", "safe", "armed", "hold"];
const PAGE_FIELDS = ["test", "rig", "controller", "structure.frequency_hz", "ground_motion.scale",
                     "rig.sensors.lvdt_noise_rms", "rig.sensors.load_cell_noise_rms"];
const EDITABLE = ["structure.frequency_hz", "ground_motion.scale", "rig.sensors.lvdt_noise_rms",
                  "rig.sensors.load_cell_noise_rms"];
const LIVE_WINDOW_S = 10;

// What the page has, for the operator and for the browser tests (tests/dashboard).
const rths = window.rths = {
  run: null, tickRate: 1024, received: 0, status: null, ended: false, errors: [],
  data: {t: [], xr: [], xd: [], xm: [], f: [], xc: [], e: [], s: []},
  rate: 0, redraws: 0,
};
let source = null;
let plots = [];
let drawing = null;
let dirty = new Set();
let rateWindow = [];

const $ = (id) => document.getElementById(id);

async function api(method, path, body) {
  const options = {method, headers: {}};
  if (body !== undefined) {
    options.headers["Content-Type"] = "application/json";
    options.body = JSON.stringify(body);
  }
  const response = await fetch(path, options);
  let json = null;
  try { json = await response.json(); } catch (e) { json = {error: `HTTP ${response.status}`}; }
  return {status: response.status, json};
}

// A typed value: a number when it reads as one, else the text as typed, so that the server's
// reader (not this page) says what is wrong with it.
function typed(text) {
  const trimmed = text.trim();
  if (trimmed !== "" && Number.isFinite(Number(trimmed))) return Number(trimmed);
  return trimmed;
}

function choice() {
  const request = {test: $("test").value, edits: {}};
  if ($("rig").value) request.rig = $("rig").value;
  const controller = $("controller").value;
  if (controller.startsWith("design:")) request.design = controller.slice(7);
  if (controller === "strategy:inner_loop_only") request.edits.controller = {strategy: "inner_loop_only"};
  if (controller === "strategy:linear_inverse")
    request.edits.controller = {strategy: "linear_inverse", alpha: typed($("alpha").value)};
  for (const field of EDITABLE) if (dirty.has(field)) request.edits[field] = typed($(field).value);
  return request;
}

function clearErrors() {
  rths.errors = [];
  for (const node of document.querySelectorAll("[data-error-for]")) node.textContent = "";
  for (const field of PAGE_FIELDS) { const input = $(field); if (input) input.classList.remove("invalid"); }
}

function showErrors(errors) {
  clearErrors();
  rths.errors = errors;
  for (const error of errors) {
    const field = PAGE_FIELDS.includes(error.page_field) ? error.page_field : "test";
    document.querySelector(`[data-error-for="${field}"]`).textContent = error.message;
    const input = $(field);
    if (input) input.classList.add("invalid");
  }
}

function showFields(fields, fill) {
  if (fill) {
    $("structure.frequency_hz").value = fields.w_hz;
    $("ground_motion.scale").value = fields["ground_motion.scale"];
    $("rig.sensors.lvdt_noise_rms").value = fields["rig.sensors.lvdt_noise_rms"];
    $("rig.sensors.load_cell_noise_rms").value = fields["rig.sensors.load_cell_noise_rms"];
    dirty.clear();
  }
  $("choice-summary").textContent =
    `${fields.name}: ${fields.controller}; ${fields.duration_s.toFixed(2)} s (${fields.ticks} ticks), ` +
    `${fields.storeys} storey${fields.storeys > 1 ? "s" : ""}` +
    (fields.start_on_configure ? "; the rig starts running on configure" : "; Start arms and starts the supervisor");
}

// Reads the choice on the server; returns the answer's JSON when accepted, else null.
async function check(path, fill) {
  const {status, json} = await api("POST", path, choice());
  if (status === 200 && json.ok) {
    clearErrors();
    showFields(json.fields, fill);
    return json;
  }
  if (json.errors) showErrors(json.errors);
  else showErrors([{page_field: "test", message: json.error || `HTTP ${status}`}]);
  $("choice-summary").textContent = "";
  return null;
}

async function loadFiles() {
  const {json} = await api("GET", "/api/files");
  const tests = $("test");
  for (const path of json.test) tests.add(new Option(path, path));
  const preferred = json.test.find((p) => p.endsWith("tests/thesis-worst-case-5hz.json"));
  if (preferred) tests.value = preferred;
  for (const path of json.rig) $("rig").add(new Option(path, path));
  for (const path of json.design) $("controller").add(new Option(`design: ${path}`, `design:${path}`));
  await check("/api/validate", true);
}

function plotOptions(title, series, width, extra = {}) {
  return Object.assign({
    title, width, height: 150,
    scales: {x: {time: false}},
    legend: {live: false},
    cursor: {show: false},
    series: [{label: "t (s)"}].concat(series),
    // Numbers drawn with an ASCII minus and three significant digits.
    axes: [{}, {size: 64, space: 16, values: (u, splits) => splits.map((v) => (Math.abs(v) < 1e-12 ? "0" : Number(v.toPrecision(3)).toString()))}],
  }, extra);
}

function createPlots() {
  for (const plot of plots) plot.destroy();
  const width = Math.max(400, $("plots").clientWidth - 30);
  const d = rths.data;
  const stateAxis = {values: (u, ticks) => ticks.map((v) => STATE_NAMES[v] || ""), splits: () => [0, 1, 3, 4, 5], size: 64};
  plots = [
    new uPlot(plotOptions("displacement", [
      {label: "x_ref", stroke: "#9e9e9e", width: 1},
      {label: "x_d (numerical)", stroke: "#1565c0", width: 1},
      {label: "x_m (LVDT)", stroke: "#ef6c00", width: 1, dash: [4, 3]}], width),
      [d.t, d.xr, d.xd, d.xm], $("plot-displacement")),
    new uPlot(plotOptions("measured force f_m", [{label: "f_m", stroke: "#6a1b9a", width: 1}], width),
      [d.t, d.f], $("plot-force")),
    new uPlot(plotOptions("command", [
      {label: "x_c (DAC)", stroke: "#2e7d32", width: 1},
      {label: "x_d", stroke: "#1565c0", width: 1, dash: [4, 3]}], width),
      [d.t, d.xc, d.xd], $("plot-command")),
    new uPlot(plotOptions("tracking error x_m - x_d", [{label: "x_m - x_d", stroke: "#c62828", width: 1}], width),
      [d.t, d.e], $("plot-error")),
    new uPlot(plotOptions("safety state", [{label: "state", stroke: "#37474f", width: 2,
                                             paths: uPlot.paths.stepped({align: 1})}], width,
      {height: 120, scales: {x: {time: false}, y: {range: [-0.3, 5.3]}}, axes: [{}, stateAxis]}),
      [d.t, d.s], $("plot-state")),
  ];
}

function resetData() {
  for (const key of Object.keys(rths.data)) rths.data[key] = [];
  rths.received = 0;
  rths.ended = false;
  rths.status = null;
  rths.storeys = null;
  rths.storeyPeak = 0;
  rateWindow = [];
}

function onRecords(event) {
  const block = JSON.parse(event.data);
  // A multi-storey structure: every storey's numerical displacement at the block's last tick.
  if (block.storeys) {
    rths.storeys = block.storeys;
    for (const x of block.storeys) rths.storeyPeak = Math.max(rths.storeyPeak, Math.abs(x));
  }
  const d = rths.data;
  const n = block.xd.length;
  for (let i = 0; i < n; ++i) {
    d.t.push((block.first + i) / rths.tickRate);
    d.xr.push(block.xr[i]); d.xd.push(block.xd[i]); d.xm.push(block.xm[i]);
    d.f.push(block.f[i]); d.xc.push(block.xc[i]); d.s.push(block.s[i]);
    d.e.push(block.xm[i] - block.xd[i]);
  }
  rths.received = d.t.length;
  const now = performance.now();
  rateWindow.push([now, n]);
  while (rateWindow.length && now - rateWindow[0][0] > 1000) rateWindow.shift();
  rths.rate = rateWindow.reduce((sum, entry) => sum + entry[1], 0);
}

function text(id, value) { $(id).textContent = value; }

function onStatus(event) {
  const status = JSON.parse(event.data);
  rths.status = status;
  rths.tickRate = status.tick_rate_hz;
  const safety = status.safety;
  for (const id of ["safety-state", "safety-state-detail"]) {
    $(id).textContent = safety.state;
    $(id).className = `state ${safety.state}`;
  }
  text("safety-first-cause", safety.first_cause);
  text("safety-latched", safety.latched.length ? safety.latched.join(", ") : "none");
  text("safety-answer", safety.last_command_result);
  text("safety-estop", safety.emergency_stop ? "OPEN (E-stop pressed)" : "closed");
  text("safety-outputs", `program hold ${safety.program_hold ? "ON" : "off"}, hydraulics ${safety.hydraulics_off ? "OFF" : "on"}`);
  text("safety-command", safety.command.toPrecision(6));
  text("run-time", (status.tick / status.tick_rate_hz).toFixed(3));
  text("run-duration", `${(status.ticks / status.tick_rate_hz).toFixed(2)} s`);
  text("run-lag", status.lag_ticks);
  const estop = $("estop");
  estop.textContent = safety.emergency_stop ? "Release E-stop" : "E-stop";
  estop.classList.toggle("open", safety.emergency_stop);
  if (status.outputs) showReport(status.outputs);
}

function showReport(outputs) {
  if (!$("report").hidden) return;
  $("report").hidden = false;
  const summary = outputs.summary || {};
  const lines = ["stable", "instability_reason", "safety_state", "ticks_run", "normalised_rms_rths_error",
                 "rms_tracking_error", "peak_tracking_error", "delay_s", "peak_measured_force", "peak_command", "history_checksum"]
    .filter((key) => key in summary).map((key) => `${key}: ${summary[key]}`);
  if (outputs.error) lines.push(`could not write the results: ${outputs.error}`);
  text("report-summary", lines.join("\n"));
  $("csv-download").href = `/api/run/history.csv?run=${rths.run}`;
  $("summary-download").href = `/api/run/summary.json?run=${rths.run}`;
  const box = $("report-plots");
  box.replaceChildren();
  for (const name of outputs.plots) {
    const image = new Image();
    image.alt = name;
    image.src = `/api/run/plot/${name}?run=${rths.run}`;
    box.appendChild(image);
  }
}

function redraw() {
  const d = rths.data;
  const count = d.t.length;
  if (!plots.length || count === rths.drawn) return;
  rths.drawn = count;
  const end = d.t[count - 1] || 0;
  const range = rths.ended ? {min: 0, max: end} : {min: Math.max(0, end - LIVE_WINDOW_S), max: Math.max(end, 1)};
  const sets = [[d.t, d.xr, d.xd, d.xm], [d.t, d.f], [d.t, d.xc, d.xd], [d.t, d.e], [d.t, d.s]];
  plots.forEach((plot, i) => {
    plot.batch(() => {
      plot.setData(sets[i], false);
      plot.setScale("x", range);
      if (i < 4) {
        // y from what the window shows
        const first = d.t.findIndex((t) => t >= range.min);
        let lo = Infinity, hi = -Infinity;
        for (let s = 1; s < sets[i].length; ++s)
          for (let k = Math.max(0, first); k < count; ++k) {
            const v = sets[i][s][k];
            if (v < lo) lo = v;
            if (v > hi) hi = v;
          }
        if (lo < hi) plot.setScale("y", {min: lo - 0.05 * (hi - lo), max: hi + 0.05 * (hi - lo)});
      }
    });
  });
  if (drawing) {
    // One storey: x_d and x_m. Several: every storey's numerical displacement, and the measured
    // layer the same but for the specimen's storey, which shows the LVDT's x_m.
    let numerical = [d.xd[count - 1]];
    let measured = [d.xm[count - 1]];
    if (rths.storeys && rths.storeys.length > 1) {
      numerical = rths.storeys;
      measured = rths.storeys.slice();
      measured[rths.actuatorStorey] = d.xm[count - 1];
    }
    Structure.update(drawing, {numerical, measured});
  }
  rths.redraws += 1;
  text("records-received", count);
  text("records-rate", rths.rate);
}

function openStream(run) {
  if (source) source.close();
  source = new EventSource(`/api/run/stream?run=${run}`);
  source.addEventListener("records", onRecords);
  source.addEventListener("status", onStatus);
  source.addEventListener("end", () => {
    rths.ended = true;
    source.close();
    rths.drawn = -1;
    redraw();
  });
}

async function load() {
  const answer = await check("/api/run", false);
  if (!answer) return;
  rths.run = answer.run;
  resetData();
  $("report").hidden = true;
  createPlots();
  drawing = Structure.create($("structure"), answer.fields.storeys);
  // The magnification: the reference peak is known only as the run goes; until then, the
  // record's scale of the thesis structure. It is set again from the first second of data.
  rths.actuatorStorey = answer.fields.actuator_storey || 0;
  rths.lengthUnit = answer.fields.length_unit || "in";
  Structure.magnify(drawing, 0.02, rths.lengthUnit);
  text("structure-note", answer.fields.storeys > 1
    ? `storey ${(answer.fields.actuator_storey || 0) + 1} is the specimen (dashed: its measured x_m); the others are numerical`
    : "one storey: the numerical part and the specimen share its displacement");
  for (const id of ["start", "hold", "reset", "estop"]) $(id).disabled = false;
  onStatus({data: JSON.stringify(answer.status)});
  openStream(answer.run);
}

async function control(path, body) {
  const {status, json} = await api("POST", path, body);
  if (status !== 202) showErrors([{page_field: "test", message: json.error || `HTTP ${status}`}]);
}

function wire() {
  for (const field of EDITABLE) $(field).addEventListener("input", () => dirty.add(field));
  $("test").addEventListener("change", () => { dirty.clear(); check("/api/validate", true); });
  $("rig").addEventListener("change", () => check("/api/validate", true));
  $("controller").addEventListener("change", () => {
    $("alpha-row").hidden = $("controller").value !== "strategy:linear_inverse";
    check("/api/validate", false);
  });
  $("validate").addEventListener("click", () => check("/api/validate", false));
  $("load").addEventListener("click", load);
  $("start").addEventListener("click", async () => {
    await control("/api/run/speed", {speed: Number($("speed").value)});
    await control("/api/run/start");
  });
  $("speed").addEventListener("change", () => { if (rths.run) control("/api/run/speed", {speed: Number($("speed").value)}); });
  $("hold").addEventListener("click", () => control("/api/run/hold"));
  $("reset").addEventListener("click", () => control("/api/run/reset"));
  $("estop").addEventListener("click", () => {
    const open = rths.status && rths.status.safety.emergency_stop;
    control(open ? "/api/run/release-estop" : "/api/run/estop");
  });
  setInterval(() => {
    redraw();
    // Magnify the drawing from the reference peak seen so far.
    const d = rths.data;
    if (drawing && d.xr.length) {
      let peak = 0;
      for (let k = Math.max(0, d.xr.length - 4096); k < d.xr.length; ++k) peak = Math.max(peak, Math.abs(d.xr[k]));
      // The top of a multi-storey frame moves more than the actuated storey: scale to the largest.
      peak = Math.max(peak, rths.storeyPeak || 0);
      if (peak > 0 && (drawing.peak === undefined || peak > drawing.peak * 1.5)) {
        drawing.peak = peak;
        Structure.magnify(drawing, peak, rths.lengthUnit);
      }
    }
  }, 125);
}

wire();
loadFiles();
