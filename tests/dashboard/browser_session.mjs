// What the dashboard's browser test and its stream measurement share: their arguments, the
// server started on a free port of 127.0.0.1, and Debian's chromium started headless with the
// flags that work on this kind of machine (no network beyond loopback) and a fresh profile.
import {spawn} from "node:child_process";
import {createRequire} from "node:module";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

// "--key value" pairs into an object.
export function parseArguments(argv) {
  const args = {};
  for (let i = 0; i + 1 < argv.length; i += 2) args[argv[i].replace(/^--/, "")] = argv[i + 1];
  return args;
}

// `rths dashboard --port 0 ...` from the repository; resolves with the process and its URL.
export function startDashboard(rths, source, extraArguments) {
  return new Promise((resolve, reject) => {
    const server = spawn(path.resolve(rths), ["dashboard", "--port", "0", ...extraArguments],
                         {cwd: source, stdio: ["ignore", "pipe", "inherit"]});
    let text = "";
    server.stdout.on("data", (chunk) => {
      text += chunk;
      const found = text.match(/serving (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (found) resolve({server, url: found[1]});
    });
    server.on("error", reject);
    server.on("exit", (code) => reject(new Error(`rths dashboard exited (${code}) before serving: ${text}`)));
    setTimeout(() => reject(new Error("rths dashboard did not say where it serves within 30 s")), 30000);
  });
}

// Headless chromium through puppeteer-core from host-tools/dashboard/node_modules.
export async function launchChromium(source, viewport) {
  const require = createRequire(path.resolve(source, "host-tools/dashboard/package.json"));
  const puppeteer = require("puppeteer-core");
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "rths-chromium-"));
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    userDataDir: profile,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           `--window-size=${viewport.width},${viewport.height}`],
    defaultViewport: viewport,
  });
  const close = async () => {
    await browser.close();
    fs.rmSync(profile, {recursive: true, force: true});
  };
  return {browser, close};
}

// Named checks that print as they go and count; a test exits non-zero if any failed.
export function checker() {
  const results = {passed: 0, failed: 0};
  results.check = (condition, what) => {
    if (condition) {
      results.passed += 1;
      console.log(`ok: ${what}`);
    } else {
      results.failed += 1;
      console.log(`FAILED: ${what}`);
    }
  };
  return results;
}

// A copy of the thesis worst case with its paths made absolute, `changes` applied (e.g. a
// duration), written as `name` into `folder`; returns the copy's path.
export function thesisWorstCaseCopy(source, folder, name, changes) {
  const examples = path.join(source, "examples/tests");
  const test = JSON.parse(fs.readFileSync(path.join(examples, "thesis-worst-case-5hz.json"), "utf8"));
  test.controller.design = path.resolve(examples, test.controller.design);
  test.rig = path.resolve(examples, test.rig);
  test.ground_motion.file = path.resolve(examples, test.ground_motion.file);
  Object.assign(test, changes);
  const file = path.join(folder, name);
  fs.writeFileSync(file, JSON.stringify(test));
  return file;
}

// The end of every browser test, whatever happened before: close the browser, stop the server
// (it must exit 0 on SIGTERM), remove the test's own folder; returns the exit code.
export async function endSession({chromium, server, folder, results, exitCode}) {
  if (chromium) await chromium.close();
  server.kill("SIGTERM");
  const code = await new Promise((resolve) => server.on("exit", (c) => resolve(c)));
  results.check(code === 0, `the server stops cleanly on SIGTERM (exit ${code})`);
  fs.rmSync(folder, {recursive: true, force: true});
  return code === 0 && results.failed === 0 ? exitCode : 1;
}
