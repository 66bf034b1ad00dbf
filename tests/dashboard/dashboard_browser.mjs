// The dashboard in a real browser: `rths dashboard` on a free port of 127.0.0.1, Debian's
// chromium (headless) driven by puppeteer-core from host-tools/dashboard/node_modules. It loads
// the page, starts the thesis worst case, sees the plots receive data, presses E-stop and sees
// the supervisor trip and the command held at its safe value, waits for the report, and loads a
// bad test file to see the field named beside it. Screenshots go to the output folder.
//
// usage: node dashboard_browser.mjs --rths RTHS --source REPO --out DIR
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import {checker, endSession, launchChromium, parseArguments, startDashboard, thesisWorstCaseCopy} from "./browser_session.mjs";

const args = parseArguments(process.argv.slice(2));
const out = path.resolve(args.out);
fs.rmSync(out, {recursive: true, force: true});
fs.mkdirSync(out, {recursive: true});
const results = checker();
const check = results.check;

// A folder of the test's own, allowed with --allow: one bad test file in it.
const mine = fs.mkdtempSync(path.join(os.tmpdir(), "rths-dashboard-"));
fs.writeFileSync(path.join(mine, "bad-frequency.json"), JSON.stringify({
  name: "bad: negative w",
  structure: {recipe: "thesis_table1", frequency_hz: -5},
  controller: {strategy: "inner_loop_only"},
  // Everything else valid (the reader reads the rig first, for its rate): w is the one bad field.
  ground_motion: {file: path.resolve(args.source, "../shared/data/ground-motions/I-ELC180.AT2"), scale: 0.1, units: "in/s^2"},
  rig: path.resolve(args.source, "examples/rigs/thesis-rig.json"),
}));

// The thesis worst case as in examples/tests, with a long free-vibration tail (600 s in all):
// paced at 2x it would run for 5 minutes, so the E-stop below comes before its end however slow
// the machine (at load 10 on 2 cores the page took 60 s from Start to the press: a 120 s copy
// had ended by then); the E-stop ends it 2 s after the trip.
thesisWorstCaseCopy(args.source, mine, "thesis-worst-case-5hz-600s.json",
                    {name: "Thesis worst case: w = 5 Hz, El Centro 1940 NS (600 s)", duration_s: 600});

const {server, url} = await startDashboard(args.rths, args.source, ["--allow", mine, "--out", path.join(out, "results")]);
const shot = (page, name) => page.screenshot({path: path.join(out, name), fullPage: true});
let exitCode = 1;
let chromium = null;
try {
  chromium = await launchChromium(args.source, {width: 1500, height: 1100});
  const page = await chromium.browser.newPage();
  const consoleErrors = [];
  page.on("pageerror", (error) => consoleErrors.push(String(error)));
  // The refusals the page provokes on purpose (422: the bad test file) are logged by the
  // browser as failed loads; anything else is an error of the page.
  page.on("console", (message) => {
    if (message.type() === "error" && !message.text().includes("status of 422")) consoleErrors.push(message.text());
  });
  page.setDefaultTimeout(120000);
  await page.goto(url, {waitUntil: "load"});

  // The file lists and the thesis worst case, read by the server.
  await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("Thesis worst case"));
  check(await page.$eval("#test", (s) => s.value.endsWith("examples/tests/thesis-worst-case-5hz.json")),
        "the thesis worst case is chosen by default");
  check(await page.$eval("#structure\\.frequency_hz", (i) => Number(i.value)) === 5, "w is filled in from the file (5 Hz)");

  // The long copy, at 2x real time.
  await page.select("#test", path.join(mine, "thesis-worst-case-5hz-600s.json"));
  await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("(600 s)"));
  await page.select("#speed", "2");
  await page.click("#load");
  await page.waitForFunction(() => window.rths.run !== null && !document.getElementById("start").disabled);
  await page.click("#start");
  await page.waitForFunction(() => window.rths.received >= 3 * 1024, {timeout: 60000});
  await page.waitForFunction(() => window.rths.redraws > 2);
  const live = await page.evaluate(() => ({
    state: window.rths.status.safety.state,
    records: window.rths.received,
    peak: Math.max(...window.rths.data.xd.map(Math.abs)),
    measuredPeak: Math.max(...window.rths.data.xm.map(Math.abs)),
    ticksInOrder: window.rths.data.t.every((t, k) => Math.abs(t - k / 1024) < 1e-9),
    plotted: [...document.querySelectorAll("#plots canvas")].length,
    drawn: document.querySelector("#structure [data-layer=numerical] rect").getAttribute("x"),
  }));
  check(live.state === "running", `the supervisor runs (state ${live.state})`);
  check(live.records >= 3072 && live.ticksInOrder, `the plots receive every tick in order (${live.records} records)`);
  check(live.peak > 1e-4 && live.measuredPeak > 1e-4, `x_d and x_m move (peaks ${live.peak}, ${live.measuredPeak})`);
  check(live.plotted >= 5, `five plots are drawn (${live.plotted} canvases)`);
  check(live.drawn !== null && Number(live.drawn) !== 77, `the storey is drawn displaced (x = ${live.drawn})`);
  await shot(page, "dashboard-running.png");

  // E-stop: the chain opens, the supervisor trips on it, the command is held.
  const pressedAt = await page.evaluate(() => window.rths.received);
  const before = await page.evaluate(() => window.rths.status.finished);
  check(!before, "the run has not ended before the E-stop is pressed");
  await page.click("#estop");
  await page.waitForFunction(() => window.rths.status.safety.state === "tripped");
  // The window of the check counts from the trip's own record, not from the press: the trip
  // comes at the run's next piece after the request (up to pace x 16 ticks, plus the request's
  // way), and the status saying "tripped" may reach the page before the records that hold it.
  await page.waitForFunction(() => {
    const trip = window.rths.data.s.indexOf(1);
    return trip >= 0 && window.rths.received >= trip + 300;
  });
  const stopped = await page.evaluate(() => {
    const d = window.rths.data;
    const trip = d.s.indexOf(1);
    const after = d.xc.slice(trip);
    return {
      cause: window.rths.status.safety.first_cause,
      hydraulicsOff: window.rths.status.safety.hydraulics_off,
      shown: document.getElementById("safety-state").textContent,
      causeShown: document.getElementById("safety-first-cause").textContent,
      trip, held: d.xc[trip - 1], moving: d.xc[trip - 1] !== d.xc[trip - 200],
      allHeld: after.every((x) => x === d.xc[trip - 1]), count: after.length,
    };
  });
  check(stopped.cause === "emergency_stop" && stopped.causeShown === "emergency_stop",
        `the first cause is the E-stop (${stopped.cause}, shown ${stopped.causeShown})`);
  check(stopped.shown === "tripped", `the page shows the supervisor tripped (${stopped.shown})`);
  check(stopped.trip >= pressedAt, `the trip comes after the press (tick ${stopped.trip} >= ${pressedAt})`);
  check(stopped.moving && stopped.allHeld && stopped.count >= 300,
        `the command, moving before, is held at ${stopped.held} for all ${stopped.count} ticks after the trip (the rig's E-stop action: hydraulics_off)`);
  check(stopped.hydraulicsOff, "hydraulics off is asked for");
  await shot(page, "dashboard-emergency-stop.png");

  // The run ends 2 s after the trip; the report's plots and the CSV follow.
  // (gnuplot draws four plots of every tick first: slow on a loaded machine)
  await page.waitForFunction(() => window.rths.ended && !document.getElementById("report").hidden, {timeout: 240000});
  await page.waitForFunction(() => [...document.querySelectorAll("#report-plots img")].every((i) => i.complete && i.naturalWidth > 0));
  const report = await page.evaluate(async () => {
    const csv = await (await fetch(document.getElementById("csv-download").href)).text();
    return {plots: document.querySelectorAll("#report-plots img").length, lines: csv.trim().split("\n").length,
            header: csv.slice(0, 30), received: window.rths.received, ticks: window.rths.status.tick, run: window.rths.run};
  });
  check(report.plots === 4, `the report shows its four plots (${report.plots})`);
  check(report.header.startsWith("time_s,ground_acceleration") && report.lines === report.ticks + 1,
        `the CSV download has a row for each of the ${report.ticks} ticks run (${report.lines - 1})`);
  check(report.received === report.ticks, `the page received every tick run (${report.received} of ${report.ticks})`);
  // 2 s after the trip, whenever it came: an E-stop in strong motion used to be cut short by the
  // divergence abort of the drifting held substructure (tick 4740 after a trip at 4301).
  check(report.ticks === stopped.trip + 2 * 1024 + 1, `the run ended 2 s after the trip (${report.ticks} ticks run, trip at ${stopped.trip})`);
  await shot(page, "dashboard-report.png");

  // A multi-storey structure: the example 3-storey frame (first storey physical, 4096 Hz). The
  // drawing moves every storey with its own numerical displacement, and the specimen's storey
  // of the measured layer with the LVDT's x_m.
  const frame = await page.evaluate(() => [...document.querySelectorAll("#test option")].map((o) => o.value)
    .find((v) => v.endsWith("examples/tests/frame-3storey-si-4096.json")));
  check(frame !== undefined, "the 3-storey frame is among the examples");
  await page.select("#test", frame);
  await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("3 storeys"));
  await page.select("#speed", "2");
  await page.click("#load");
  await page.waitForFunction((b) => window.rths.run !== null && window.rths.run !== b && !document.getElementById("start").disabled,
                             {}, report.run);
  await page.click("#start");
  // Into El Centro's strong motion (3 s of test time), then two more redraws.
  await page.waitForFunction(() => window.rths.received >= 3 * 4096, {timeout: 120000});
  const redrawsBefore = await page.evaluate(() => window.rths.redraws);
  await page.waitForFunction((r) => window.rths.redraws > r + 2, {}, redrawsBefore);
  const storeys = await page.evaluate(() => {
    const xs = (layer) => [...document.querySelectorAll(`#structure [data-layer=${layer}] rect`)].map((r) => Number(r.getAttribute("x")));
    return {numerical: xs("numerical"), measured: xs("measured"), streamed: window.rths.storeys,
            note: document.getElementById("structure-note").textContent, unit: window.rths.lengthUnit};
  });
  const distinct = new Set(storeys.numerical).size === 3 && storeys.numerical.every((x) => x !== 77);
  check(storeys.numerical.length === 3 && distinct && storeys.streamed && storeys.streamed.length === 3,
        `three storeys drawn, each displaced by its own amount (floors at x = ${storeys.numerical.map((x) => x.toFixed(1))})`);
  check(storeys.measured[1] === storeys.numerical[1] && storeys.measured[2] === storeys.numerical[2] &&
        storeys.measured[0] !== 77,
        `the measured layer follows the numerical storeys above the specimen and the LVDT at the specimen (${storeys.measured.map((x) => x.toFixed(1))})`);
  check(storeys.note.includes("storey 1 is the specimen") && storeys.unit === "m",
        `the drawing names the specimen's storey and the rig's unit ("${storeys.note}", ${storeys.unit})`);
  await shot(page, "dashboard-3storey.png");

  // A bad test file: the reader's error beside the field it names.
  await page.select("#test", path.join(mine, "bad-frequency.json"));
  await page.waitForFunction(() => document.querySelector('[data-error-for="structure.frequency_hz"]').textContent !== "");
  const bad = await page.evaluate(() => ({
    message: document.querySelector('[data-error-for="structure.frequency_hz"]').textContent,
    marked: document.getElementById("structure.frequency_hz").classList.contains("invalid"),
  }));
  check(bad.message.includes("/structure/frequency_hz") && bad.message.includes("bad-frequency.json") && bad.marked,
        `the bad field is named beside it: "${bad.message}"`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({path: path.join(out, "dashboard-bad-field.png")});
  // The CAN node view: a bad interface name is refused beside the field; an interface this
  // machine does not have is watched and the server's reason shown (the CAN part itself runs in
  // the UML session, can_uml_dashboard_node).
  await page.$eval("#node-iface", (input) => { input.value = "../etc"; });
  await page.click("#node-watch");
  await page.waitForFunction(() => document.getElementById("node-iface-error").textContent !== "");
  const badNode = await page.evaluate(() => ({
    message: document.getElementById("node-iface-error").textContent,
    marked: document.getElementById("node-iface").classList.contains("invalid"),
    watching: document.getElementById("node-watching").textContent,
  }));
  check(badNode.message.includes("not an interface name") && badNode.marked && badNode.watching === "not watching",
        `a bad interface name is refused beside the field ("${badNode.message}", ${badNode.watching})`);
  await page.$eval("#node-iface", (input) => { input.value = "rthsnone0"; });
  await page.click("#node-watch");
  await page.waitForFunction(() => document.getElementById("node-error").textContent.includes("rthsnone0"));
  const missing = await page.evaluate(() => ({
    error: document.getElementById("node-error").textContent,
    watching: document.getElementById("node-watching").textContent,
    marked: document.getElementById("node-iface").classList.contains("invalid"),
  }));
  check(missing.watching === "watching rthsnone0" && !missing.marked,
        `a missing interface is watched and its error shown ("${missing.error}")`);
  await page.click("#node-stop");
  await page.waitForFunction(() => document.getElementById("node-watching").textContent !== "watching rthsnone0");
  const afterStop = await (await fetch(`${url}api/node/status`)).json();
  check(afterStop.watching === false && await page.$eval("#node-watching", (e) => e.textContent) === "not watching",
        `Stop ends the watch (server watching: ${afterStop.watching})`);
  check(consoleErrors.length === 0, `no errors in the page's console (${consoleErrors.join("; ")})`);
  exitCode = results.failed === 0 ? 0 : 1;
} catch (error) {
  console.log(`FAILED: ${error.stack || error}`);
  results.failed += 1;
} finally {
  exitCode = await endSession({chromium, server, folder: mine, results, exitCode});
}
console.log(`screenshots: ${out}`);
console.log(`${results.passed} passed, ${results.failed} failed`);
process.exit(exitCode);
