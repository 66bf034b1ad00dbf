// Many runs in one page session, and pages that go away: the stream of every run must reach the
// page. Seen before (docs/dashboard.md): after four runs in one page the fifth run's stream
// delivered nothing and the next run did not start; a reload recovered.
//
// In one page session, without a reload, nine runs of a 4 s copy of the thesis worst case:
// - six run to their end (as fast as the host goes, or 50x), each with every tick received,
//   its report shown and a stream that ended;
// - one is loaded and never started before the next is loaded (its stream has nothing to send);
// - one is started at real time and replaced while it runs;
// - one more runs to its end after all of those.
// Then five reloads of the page, each leaving behind a loaded run that was never started and
// its open stream (a closed tab sends nothing), and one more run that must still stream.
// The server allows 4 streams at once and Chromium 6 connections to one host: streams that
// outlive their page or their run use those up.
//
// usage: node dashboard_many_runs.mjs --rths RTHS --source REPO --out DIR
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

const mine = fs.mkdtempSync(path.join(os.tmpdir(), "rths-dashboard-runs-"));
const short = thesisWorstCaseCopy(args.source, mine, "thesis-worst-case-5hz-4s.json",
                                  {name: "Thesis worst case: w = 5 Hz, El Centro 1940 NS (4 s)", duration_s: 4});

const {server, url} = await startDashboard(args.rths, args.source, ["--allow", mine, "--out", path.join(out, "results")]);
let chromium = null;
let exitCode = 1;
try {
  chromium = await launchChromium(args.source, {width: 1500, height: 1100});
  const page = await chromium.browser.newPage();
  const consoleErrors = [];
  page.on("pageerror", (error) => consoleErrors.push(String(error)));
  page.on("console", (message) => { if (message.type() === "error") consoleErrors.push(message.text()); });
  page.setDefaultTimeout(120000);

  const openPage = async () => {
    await page.goto(url, {waitUntil: "load"});
    await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("Thesis worst case"));
    await page.select("#test", short);
    await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("(4 s)"));
  };
  // Load: a new run, its stream opened by the page; resolves with the run's id.
  const load = async () => {
    const before = await page.evaluate(() => window.rths.run);
    await page.click("#load");
    await page.waitForFunction((b) => window.rths.run !== null && window.rths.run !== b &&
                                      !document.getElementById("start").disabled, {}, before);
    return page.evaluate(() => window.rths.run);
  };
  const start = async (speed) => {
    await page.select("#speed", String(speed));
    await page.click("#start");
  };
  // To its end: every tick in the page, the report shown, the stream ended.
  const runToTheEnd = async (speed, what) => {
    const run = await load();
    await start(speed);
    await page.waitForFunction(() => window.rths.ended && !document.getElementById("report").hidden);
    // The report's plots loaded (each image decoded) before the next run replaces this one: a plot
    // still in flight when the run is replaced is answered 409 by the server (no outputs yet).
    await page.waitForFunction(() => {
      const images = [...document.querySelectorAll("#report-plots img")];
      return images.length > 0 && images.every((image) => image.complete && image.naturalWidth > 0);
    });
    const seen = await page.evaluate(() => ({
      run: window.rths.run, received: window.rths.received, ticks: window.rths.status.tick,
      finished: window.rths.status.finished, plots: document.querySelectorAll("#report-plots img").length,
      inOrder: window.rths.data.t.every((t, k) => Math.abs(t - k / 1024) < 1e-9),
    }));
    check(seen.run === run && seen.finished && seen.ticks === 4096 && seen.received === seen.ticks && seen.inOrder &&
          seen.plots === 4,
          `${what}: run ${run} streamed all ${seen.received} of its ${seen.ticks} ticks in order and ended with its report (${seen.plots} plots)`);
  };

  await openPage();
  await runToTheEnd(0, "run 1 (as fast as the host goes)");
  await runToTheEnd(50, "run 2 (50x)");
  // Loaded, never started, replaced: its stream has nothing to send until it is gone.
  await load();
  // Started at real time and replaced while it runs.
  await load();
  await start(1);
  await page.waitForFunction(() => window.rths.received >= 256);
  await runToTheEnd(0, "run 5, after a run that never started and one replaced while running");
  await runToTheEnd(0, "run 6");
  await runToTheEnd(50, "run 7");
  await runToTheEnd(0, "run 8");
  await runToTheEnd(0, "run 9, the ninth in one page session");

  // Five pages that go away while their run waits to start, each leaving its stream open (a closed
  // tab sends nothing), then one more run that must still stream. Left out of the suite from
  // 10:00 to 11:30 on 2026-12-17 as an open defect; it passed 9 of 9 times at loads of 7 to 10
  // after the report race was fixed (DashboardRunReport), and is back.
  for (let i = 0; i < 5; ++i) {
    await openPage();
    await load();
  }
  await openPage();
  await runToTheEnd(0, "a run after five pages left with open streams");
  const status = await (await fetch(`${url}api/run/status`)).json();
  check(status.finished && status.tick === 4096, `the server's status agrees (tick ${status.tick}, finished ${status.finished})`);
  await page.screenshot({path: path.join(out, "dashboard-many-runs.png"), fullPage: true});
  check(consoleErrors.length === 0, `no errors in the page's console (${consoleErrors.join("; ")})`);
  exitCode = results.failed === 0 ? 0 : 1;
} catch (error) {
  console.log(`FAILED: ${error.stack || error}`);
  results.failed += 1;
} finally {
  exitCode = await endSession({chromium, server, folder: mine, results, exitCode});
}
console.log(`${results.passed} passed, ${results.failed} failed`);
process.exit(exitCode);
