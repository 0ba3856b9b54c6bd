// CPU profile of the page's start-up in a fresh browser: for each stage between the marks
// of window.bernsteinTimes (the wasm started, the graphics ready, the canvas renderer and
// the app made, the first frame laid out), the functions with the most self and inclusive
// time. Usage: KEEP_NAMES=1 web/build.sh && node web/startup_cpu.mjs
// (DEVICE=phone and CPU=4 as for web/startup_probe.mjs.)
import { serve, launch, launchHiDpi, devices } from "./harness.mjs";
const device = process.env.DEVICE ? devices[process.env.DEVICE] : null;
const cpu = Number(process.env.CPU || 1);
const { server, base } = await serve();
const browser = await (device ? launchHiDpi() : launch());
const page = await browser.newPage(device || { viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
const cdp = await page.context().newCDPSession(page);
if (cpu > 1) await cdp.send("Emulation.setCPUThrottlingRate", { rate: cpu });
await cdp.send("Profiler.enable");
await cdp.send("Profiler.setSamplingInterval", { interval: 200 });
await cdp.send("Profiler.start");
await page.goto(base + "?backend=webgl&notour", { waitUntil: "load" });
await page.waitForFunction(() => window.bernsteinTimes && window.bernsteinTimes.first_frame, null, { timeout: 60000 });
const nowMs = await page.evaluate(() => performance.now());
const { profile } = await cdp.send("Profiler.stop");
const times = await page.evaluate(() => window.bernsteinTimes);
console.log(JSON.stringify(times));
// Self and inclusive time per function, split into stages by the samples' times.
const byId = new Map(profile.nodes.map((n) => [n.id, n]));
const parent = new Map();
for (const n of profile.nodes) for (const c of n.children || []) parent.set(c, n.id);
// The profile's clock (µs) against the page's performance.now() (ms), read together.
const origin = profile.endTime - nowMs * 1000;
let t = profile.startTime;
const phases = [["before_wasm", times.wasm_started], ["graphics", times.graphics_ready], ["renderer", times.renderer_made], ["app", times.app_made], ["first_frame", times.first_frame], ["after", 1e12]];
const acc = phases.map(() => new Map());
const stackAcc = phases.map(() => new Map());
for (let i = 0; i < profile.samples.length; i++) {
  t += profile.timeDeltas[i];
  const ms = (t - origin) / 1000;
  const p = phases.findIndex(([, end]) => ms < end);
  const n = byId.get(profile.samples[i]);
  const name = n.callFrame.functionName || "(" + n.callFrame.url.split("/").pop() + ")";
  acc[p].set(name, (acc[p].get(name) || 0) + profile.timeDeltas[i] / 1000);
  // Inclusive: once for each distinct function on the sample's stack.
  const seen = new Set();
  for (let id = n.id; id !== undefined; id = parent.get(id)) {
    const f = byId.get(id).callFrame.functionName || "(anon)";
    if (seen.has(f)) continue;
    seen.add(f);
    stackAcc[p].set(f, (stackAcc[p].get(f) || 0) + profile.timeDeltas[i] / 1000);
  }
}
phases.forEach(([name], p) => {
  const total = [...acc[p].values()].reduce((a, b) => a + b, 0);
  console.log(`\n== ${name}: ${total.toFixed(0)} ms sampled`);
  const top = [...acc[p].entries()].sort((a, b) => b[1] - a[1]).slice(0, 12);
  for (const [f, v] of top) console.log(`  self ${v.toFixed(1).padStart(7)}  ${f.slice(0, 150)}`);
  const inc = [...stackAcc[p].entries()].sort((a, b) => b[1] - a[1]).slice(0, 40);
  for (const [f, v] of inc) console.log(`  incl ${v.toFixed(1).padStart(7)}  ${f.slice(0, 150)}`);
});
await browser.close();
server.close();
