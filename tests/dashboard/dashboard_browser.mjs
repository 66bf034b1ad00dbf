// The dashboard in a real browser: `rths dashboard` on a free port of 127.0.0.1, Debian's
// chromium (headless) driven by puppeteer-core from host-tools/dashboard/node_modules. It loads
// the page, starts the thesis worst case, sees the plots receive data, presses E-stop and sees
// the supervisor trip and the command held at its safe value, waits for the report, and loads a
// bad test file to see the field named beside it. Screenshots go to the output folder.
//
// usage: node dashboard_browser.mjs --rths RTHS --source REPO --out DIR
import {spawn} from "node:child_process";
import {createRequire} from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, value, i, all) =>
  (i % 2 === 0 ? pairs.concat([[value.replace(/^--/, ""), all[i + 1]]]) : pairs), []));
const require = createRequire(path.join(args.source, "host-tools/dashboard/package.json"));
const puppeteer = require("puppeteer-core");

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
  ground_motion: {file: "nowhere.AT2", scale: 0.1},
  rig: "nowhere.json",
}));

function startServer() {
  return new Promise((resolve, reject) => {
    const server = spawn(path.resolve(args.rths), ["dashboard", "--port", "0", "--allow", mine, "--out", path.join(out, "results")],
                         {cwd: args.source, stdio: ["ignore", "pipe", "inherit"]});
    let text = "";
    server.stdout.on("data", (chunk) => {
      text += chunk;
      const found = text.match(/serving (http:\/\/127\.0\.0\.1:(\d+)\/)/);
      if (found) resolve({server, url: found[1]});
    });
    server.on("exit", (code) => reject(new Error(`rths dashboard exited (${code}) before serving: ${text}`)));
    setTimeout(() => reject(new Error("rths dashboard did not say where it serves within 30 s")), 30000);
  });
}

const {server, url} = await startServer();
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "rths-chromium-"));
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  userDataDir: profile,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1500,1100"],
  defaultViewport: {width: 1500, height: 1100},
});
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

  // Load at 2x real time (24 s for the whole test: the E-stop below comes well before its end
  // even on a loaded machine) and start.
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
  await page.waitForFunction(() => window.rths.ended && !document.getElementById("report").hidden, {timeout: 60000});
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
  check(bad.message.includes("structure.frequency_hz") && bad.message.includes("bad-frequency.json") && bad.marked,
        `the bad field is named beside it: "${bad.message}"`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({path: path.join(out, "dashboard-bad-field.png")});
  check(consoleErrors.length === 0, `no errors in the page's console (${consoleErrors.join("; ")})`);
  exitCode = results.failed === 0 ? 0 : 1;
} catch (error) {
  console.log(`FAILED: ${error.stack || error}`);
  results.failed += 1;
} finally {
  await browser.close();
  server.kill("SIGTERM");
  const code = await new Promise((resolve) => server.on("exit", (c) => resolve(c)));
  check(code === 0, `the server stops cleanly on SIGTERM (exit ${code})`);
  if (code !== 0) exitCode = 1;
  fs.rmSync(profile, {recursive: true, force: true});
  fs.rmSync(mine, {recursive: true, force: true});
}
console.log(`screenshots: ${out}`);
console.log(`${results.passed} passed, ${results.failed} failed`);
process.exit(results.failed === 0 ? exitCode : 1);
