// swarm view in a real browser: Debian's chromium, headless, driven by
// playwright-core (it downloads nothing; the page needs no internet). Starts a
// real-time run and the viewer, loads the page, checks that the step counter
// advances, that as many UAVs are drawn as the scenario has, and that an agent
// killed by its pid shows in the events; saves a screenshot. Stops every
// process it started, by its own pid.
// Usage: node view_test.cjs <swarm> <scenario> <domain> <out-dir> <playwright-core dir> <chromium>
"use strict";
const { spawn } = require("child_process");
const fs = require("fs");
const path = require("path");

const [swarm, scenario, domain, out, playwrightDir, chromiumPath] = process.argv.slice(2);
const started = [];

function start(args, name) {
  const child = spawn(swarm, args, { stdio: ["ignore", "pipe", "pipe"] });
  child.output = "";
  child.stdout.on("data", d => { child.output += d; });
  child.stderr.on("data", d => { child.output += d; });
  child.label = name;
  started.push(child);
  return child;
}

function stopAll() {
  for (const child of started) if (child.exitCode === null) child.kill("SIGTERM");
}

function fail(message) {
  console.error("FAILED: " + message);
  for (const child of started) console.error("--- " + child.label + ":\n" + child.output.slice(-2000));
  stopAll();
  process.exit(1);
}

const sleep = ms => new Promise(resolve => setTimeout(resolve, ms));

async function until(what, seconds, check) {
  const deadline = Date.now() + seconds * 1000;
  for (;;) {
    const value = await check();
    if (value) return value;
    if (Date.now() > deadline) fail(what + " within " + seconds + " s");
    await sleep(100);
  }
}

// The pid of the swarm-agent for `uav` on our domain, a child of our run.
function agentPid(uav) {
  for (const entry of fs.readdirSync("/proc")) {
    if (!/^\d+$/.test(entry)) continue;
    let args;
    try { args = fs.readFileSync("/proc/" + entry + "/cmdline", "utf8").split("\0"); } catch (e) { continue; }
    const at = flag => args.indexOf(flag);
    if (path.basename(args[0] || "") === "swarm-agent" && at("--uav") >= 0 && args[at("--uav") + 1] === String(uav) &&
        at("--domain") >= 0 && args[at("--domain") + 1] === domain)
      return Number(entry);
  }
  return 0;
}

async function main() {
  const { chromium } = require(playwrightDir);
  if (!fs.existsSync(chromiumPath)) fail("no browser at " + chromiumPath + " (scripts/setup.sh installs chromium)");
  // Moving targets, so that the page draws their tracks too.
  const run = start([ "run", scenario, "--mode", "realtime", "--episodes", "50", "--domain", domain, "--quiet",
                      "--agent-timeout-ms", "500", "--set", "targets.motion=random_walk" ], "swarm run");
  const viewer = start([ "view", "--port", "0", "--domain", domain ], "swarm view");
  const url = await until("the viewer to print its address", 10, () => {
    const match = viewer.output.match(/http:\/\/127\.0\.0\.1:\d+\//);
    return match && match[0];
  });
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: ["--no-sandbox"] });
  try {
    const page = await browser.newPage({ viewport: { width: 1320, height: 900 } });
    page.on("pageerror", e => fail("the page threw: " + e.message));
    await page.goto(url);
    // The step counter as the page shows it: "t / T".
    const step = () => page.evaluate(() => parseInt(document.getElementById("stat-step").textContent, 10) || -1);
    const first = await until("a first frame on the page", 20, async () => { const s = await step(); return s > 0 && s; });
    await until("the step counter to advance past " + first, 10, async () => { const s = await step(); return s !== first; });
    const drawn = await page.evaluate(() => Number(document.getElementById("scene").dataset.uavsDrawn));
    const rows = await page.locator("#uavs tr.uav").count();
    if (drawn !== 3 || rows !== 3) fail("the scenario has 3 UAVs; the page drew " + drawn + " and listed " + rows);
    await until("a moving target's track on the scene", 10,
                () => page.evaluate(() => Number(document.getElementById("scene").dataset.targetsMoved) > 0));
    const pid = await until("the agent of UAV 1", 10, () => agentPid(1));
    process.kill(pid, "SIGKILL");
    await until("'UAV 1 lost' in the page's events", 15,
                () => page.evaluate(() => document.getElementById("events").textContent.includes("UAV 1 lost")));
    await until("UAV 1 drawn as lost", 5,
                () => page.evaluate(() => document.querySelector("#uavs tr.uav:nth-child(2) .lost") !== null));
    fs.mkdirSync(out, { recursive: true });
    await page.screenshot({ path: path.join(out, "view.png"), fullPage: true });
    console.log("page at " + url + ": step " + first + " → " + (await step()) + ", 3 UAVs drawn, target tracks, UAV 1 lost; " +
                "screenshot " + path.join(out, "view.png"));
  } finally {
    await browser.close();
  }
  if (run.exitCode !== null) fail("swarm run ended early (exit " + run.exitCode + ")");
  stopAll();
}

main().catch(e => fail(e.stack || String(e)));
