// Start-up of the page in fresh browsers, as the browser test's first open: the wall time to
// the first frame and where it went (ms since navigation), and the time to the greeting's
// first trial. Usage: node web/startup_probe.mjs [runs]
//   DEVICE=phone   a phone's screen (390 × 844, 2 device pixels per CSS pixel, touch)
//   CPU=4          chromium's CPU throttling: 4× slower (a phone's CPU against this one)
import { serve, launch, launchHiDpi, devices } from "./harness.mjs";
const runs = Number(process.argv[2] || 5);
const device = process.env.DEVICE ? devices[process.env.DEVICE] : null;
if (process.env.DEVICE && !device) throw new Error(`DEVICE=${process.env.DEVICE}: one of ${Object.keys(devices)}`);
const cpu = Number(process.env.CPU || 1);
const { server, base } = await serve();
const rows = [];
for (let run = 0; run < runs; run++) {
  const browser = await (device ? launchHiDpi() : launch());
  const context = await browser.newContext(device || { viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  if (cpu > 1) {
    const cdp = await context.newCDPSession(page);
    await cdp.send("Emulation.setCPUThrottlingRate", { rate: cpu });
  }
  const t0 = Date.now();
  // A plain first open: the greeting learns the paper's trials and plays them.
  await page.goto(base + "?backend=webgl", { waitUntil: "load" });
  await page.waitForFunction(() => window.bernsteinTimes && window.bernsteinTimes.first_frame, null, { timeout: 120000 });
  const wall = Date.now() - t0;
  await page.waitForFunction(() => {
    const t = document.getElementById("app-state").textContent;
    if (t && JSON.parse(t).trials >= 1 && !window.bernsteinFirstTrial) window.bernsteinFirstTrial = performance.now();
    return !!window.bernsteinFirstTrial;
  }, null, { timeout: 120000, polling: 20 });
  const r = await page.evaluate(() => {
    const nav = performance.getEntriesByType("navigation")[0];
    const res = (s) => performance.getEntriesByType("resource").find((e) => e.name.endsWith(s));
    const t = window.bernsteinTimes;
    return [nav.domContentLoadedEventEnd, res(".wasm").responseEnd, t.wasm_started, t.graphics_ready, t.renderer_made, t.app_made, t.first_frame, window.bernsteinFirstTrial].map(Math.round);
  });
  rows.push([wall, ...r]);
  console.log([wall, ...r].join("\t"));
  await browser.close();
}
console.log("wall\tdcl\twasm\tstarted\tgraphics\trenderer\tapp\tfirst_frame\tfirst_trial  (medians below)");
const med = (i) => { const v = rows.map((r) => r[i]).sort((a, b) => a - b); return v[v.length >> 1]; };
console.log(rows[0].map((_, i) => med(i)).join("\t"));
server.close();
