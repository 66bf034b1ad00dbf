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
import {launchChromium, parseArguments, startDashboard} from "./browser_session.mjs";

const args = parseArguments(process.argv.slice(2));
const out = path.resolve(args.out);
fs.rmSync(out, {recursive: true, force: true});
fs.mkdirSync(out, {recursive: true});
const results = {passed: 0, failed: 0};
function check(condition, what) {
  if (condition) {
    results.passed += 1;
    console.log(`ok: ${what}`);
  } else {
    results.failed += 1;
    console.log(`FAILED: ${what}`);
  }
}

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

// The thesis worst case as in examples/tests, with a longer free-vibration tail (120 s in all):
// paced at 2x it runs for a minute, so the E-stop below comes before its end however slow the
// machine (a loaded CI machine took longer than the 24 s of the example's 48 s at 2x).
const example = JSON.parse(fs.readFileSync(path.join(args.source, "examples/tests/thesis-worst-case-5hz.json"), "utf8"));
const examples = path.join(args.source, "examples/tests");
example.name += " (120 s)";
example.controller.design = path.resolve(examples, example.controller.design);
example.rig = path.resolve(examples, example.rig);
example.ground_motion.file = path.resolve(examples, example.ground_motion.file);
example.duration_s = 120;
fs.writeFileSync(path.join(mine, "thesis-worst-case-5hz-120s.json"), JSON.stringify(example));

const {server, url} = await startDashboard(args.rths, args.source, ["--allow", mine, "--out", path.join(out, "results")]);
const chromium = await launchChromium(args.source, {width: 1500, height: 1100});
const browser = chromium.browser;
const shot = (page, name) => page.screenshot({path: path.join(out, name), fullPage: true});
let exitCode = 1;
try {
  const page = await browser.newPage();
  const consoleErrors = [];
  page.on("pageerror", (error) => consoleErrors.push(String(error)));
  // The refusals the page provokes on purpose (422: the bad test file) are logged by the
  // browser as failed loads; anything else is an error of the page.
  page.on("console", (message) => {
    if (message.type() === "error" && !message.text().includes("status of 422")) consoleErrors.push(message.text());
  });
  page.setDefaultTimeout(60000);
  await page.goto(url, {waitUntil: "load"});

  // The file lists and the thesis worst case, read by the server.
  await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("Thesis worst case"));
  check(await page.$eval("#test", (s) => s.value.endsWith("examples/tests/thesis-worst-case-5hz.json")),
        "the thesis worst case is chosen by default");
  check(await page.$eval("#structure\\.frequency_hz", (i) => Number(i.value)) === 5, "w is filled in from the file (5 Hz)");

  // The long copy, at 2x real time.
  await page.select("#test", path.join(mine, "thesis-worst-case-5hz-120s.json"));
  await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("(120 s)"));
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
  await page.click("#estop");
  await page.waitForFunction(() => window.rths.status.safety.state === "tripped");
  await page.waitForFunction((n) => window.rths.received > n + 200, {}, pressedAt);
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
  check(stopped.moving && stopped.allHeld && stopped.count > 200,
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
            header: csv.slice(0, 30), received: window.rths.received, ticks: window.rths.status.tick};
  });
  check(report.plots === 4, `the report shows its four plots (${report.plots})`);
  check(report.header.startsWith("time_s,ground_acceleration") && report.lines === report.ticks + 1,
        `the CSV download has a row for each of the ${report.ticks} ticks run (${report.lines - 1})`);
  check(report.received === report.ticks, `the page received every tick run (${report.received} of ${report.ticks})`);
  await shot(page, "dashboard-report.png");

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
  check(consoleErrors.length === 0, `no errors in the page's console (${consoleErrors.join("; ")})`);
  exitCode = results.failed === 0 ? 0 : 1;
} catch (error) {
  console.log(`FAILED: ${error.stack || error}`);
  results.failed += 1;
} finally {
  await chromium.close();
  server.kill("SIGTERM");
  const code = await new Promise((resolve) => server.on("exit", (c) => resolve(c)));
  check(code === 0, `the server stops cleanly on SIGTERM (exit ${code})`);
  if (code !== 0) exitCode = 1;
  fs.rmSync(mine, {recursive: true, force: true});
}
console.log(`screenshots: ${out}`);
console.log(`${results.passed} passed, ${results.failed} failed`);
process.exit(results.failed === 0 ? exitCode : 1);
