// Measures what the dashboard streams: for each pace, the records per second the page
// receives and plots, how far it falls behind the run, and the CPU time of the server (the
// run, the JSON of the stream and the HTTP) and of the browser, per second of wall time.
// Not a test (it asserts nothing); docs/dashboard.md quotes its output.
//
// usage: node tests/dashboard/measure_stream.mjs --rths build/bin/rths --source . [--seconds 8]
import {spawn} from "node:child_process";
import {createRequire} from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, value, i, all) =>
  (i % 2 === 0 ? pairs.concat([[value.replace(/^--/, ""), all[i + 1]]]) : pairs), []));
const source = path.resolve(args.source || ".");
const seconds = Number(args.seconds || 8);
const require = createRequire(path.join(source, "host-tools/dashboard/package.json"));
const puppeteer = require("puppeteer-core");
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

const server = spawn(path.resolve(args.rths), ["dashboard", "--port", "0", "--out", path.join(os.tmpdir(), "rths-measure")],
                     {cwd: source, stdio: ["ignore", "pipe", "inherit"]});
const url = await new Promise((resolve) => {
  let text = "";
  server.stdout.on("data", (chunk) => {
    text += chunk;
    const found = text.match(/serving (http:\/\/[^ ]+\/)/);
    if (found) resolve(found[1]);
  });
});
const profile = fs.mkdtempSync(path.join(os.tmpdir(), "rths-chromium-"));
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: true, userDataDir: profile,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  defaultViewport: {width: 1500, height: 1100},
});
const page = await browser.newPage();
await page.goto(url, {waitUntil: "load"});
await page.waitForFunction(() => document.getElementById("choice-summary").textContent.includes("Thesis worst case"));

console.log(`| pace | measured for | ticks run | records received by the page | records/s received | behind at the end (records) | plot redraws/s | server CPU | browser CPU |`);
console.log(`|---|---|---|---|---|---|---|---|---|`);
for (const speed of [1, 10, 50, 100, 200, 0]) {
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
await browser.close();
server.kill("SIGTERM");
fs.rmSync(profile, {recursive: true, force: true});
