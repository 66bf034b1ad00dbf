// Measures what the dashboard streams: for each pace, the records per second the page
// receives and plots, how far it falls behind the run, and the CPU time of the server (the
// run, the JSON of the stream and the HTTP) and of the browser, per second of wall time.
// Not a test (it asserts nothing); docs/dashboard.md quotes its output.
//
// usage: node tests/dashboard/measure_stream.mjs --rths build/bin/rths --source . [--seconds 8] [--paces 1,10,50,100,200,0]
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import {launchChromium, parseArguments, startDashboard} from "./browser_session.mjs";

const args = parseArguments(process.argv.slice(2));
const source = path.resolve(args.source || ".");
const seconds = Number(args.seconds || 8);
const clockTicks = 100;  // USER_HZ: /proc/PID/stat's unit on Linux

function cpuSeconds(pid) {
  // utime + stime of the process and its waited-for children (fields 14-17).
  const fields = fs.readFileSync(`/proc/${pid}/stat`, "utf8").replace(/^.*\) /, "").split(" ");
  return (Number(fields[11]) + Number(fields[12])) / clockTicks;
}
function treeCpuSeconds(root) {
  // The browser is several processes: the root and every descendant.
  let total = 0;
  const children = (pid) => {
    try { return fs.readFileSync(`/proc/${pid}/task/${pid}/children`, "utf8").trim().split(/\s+/).filter(Boolean); }
    catch (e) { return []; }
  };
  const stack = [String(root)];
  while (stack.length) {
    const pid = stack.pop();
    try { total += cpuSeconds(pid); } catch (e) { /* ended */ }
    stack.push(...children(pid));
  }
  return total;
}

const {server, url} = await startDashboard(args.rths, source, ["--out", path.join(os.tmpdir(), "rths-measure")]);
const chromium = await launchChromium(source, {width: 1500, height: 1100});
const browser = chromium.browser;
const page = await browser.newPage();
await page.goto(url, {waitUntil: "load"});
await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("Thesis worst case"));

console.log(`| pace | measured for | ticks run | records received by the page | records/s received | behind at the end (records) | plot redraws/s | server CPU | browser CPU |`);
console.log(`|---|---|---|---|---|---|---|---|---|`);
for (const speed of (args.paces || "1,10,50,100,200,0").split(",").map(Number)) {
  await page.select("#speed", String(speed));
  await page.click("#load");
  await page.waitForFunction(() => window.rths.run !== null && window.rths.received === 0 && !document.getElementById("start").disabled);
  await page.click("#start");
  const t0 = Date.now();
  const redraws0 = await page.evaluate(() => window.rths.redraws);
  const server0 = cpuSeconds(server.pid), browser0 = treeCpuSeconds(browser.process().pid);
  // Until the page has every record of a run that ended, or for `seconds` of a longer run.
  let now = null;
  for (;;) {
    await new Promise((resolve) => setTimeout(resolve, 50));
    now = await page.evaluate(() => ({received: window.rths.received, tick: window.rths.status.tick,
                                      finished: window.rths.status.finished, redraws: window.rths.redraws}));
    if ((now.finished && now.received === now.tick) || Date.now() - t0 > seconds * 1000) break;
  }
  const status = await (await fetch(`${url}api/run/status`)).json();
  const elapsed = (Date.now() - t0) / 1000;
  const serverCpu = (cpuSeconds(server.pid) - server0) / elapsed;
  const browserCpu = (treeCpuSeconds(browser.process().pid) - browser0) / elapsed;
  const label = speed === 0 ? "as fast as the host goes" : `${speed}x (${speed * 1024} ticks/s)`;
  console.log(`| ${label} | ${elapsed.toFixed(2)} s | ${status.tick} | ${now.received} | ${(now.received / elapsed).toFixed(0)} | ` +
              `${status.tick - now.received} | ${((now.redraws - redraws0) / elapsed).toFixed(1)} | ${(100 * serverCpu).toFixed(1)} % | ${(100 * browserCpu).toFixed(1)} % |`);
}
await chromium.close();
server.kill("SIGTERM");
