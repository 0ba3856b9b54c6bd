// Start-up of the page in fresh browsers, as the browser test's first open: the wall time to
// the first frame and where it went (ms since navigation). Usage: node web/startup_probe.mjs [runs]
import { serve, launch } from "./harness.mjs";
const runs = Number(process.argv[2] || 5);
const { server, base } = await serve();
const rows = [];
for (let run = 0; run < runs; run++) {
  const browser = await launch();
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
  const t0 = Date.now();
  await page.goto(base + "?backend=webgl&notour", { waitUntil: "load" });
  await page.waitForFunction(() => window.bernsteinTimes && window.bernsteinTimes.first_frame, null, { timeout: 60000 });
  const wall = Date.now() - t0;
  const r = await page.evaluate(() => {
    const nav = performance.getEntriesByType("navigation")[0];
    const res = (s) => performance.getEntriesByType("resource").find((e) => e.name.endsWith(s));
    const t = window.bernsteinTimes;
    return [nav.domContentLoadedEventEnd, res(".wasm").responseEnd, t.wasm_started, t.graphics_ready, t.renderer_made, t.app_made, t.first_frame].map(Math.round);
  });
  rows.push([wall, ...r]);
  console.log([wall, ...r].join("\t"));
  await browser.close();
}
console.log("wall\tdcl\twasm\tstarted\tgraphics\trenderer\tapp\tfirst_frame  (medians below)");
const med = (i) => { const v = rows.map((r) => r[i]).sort((a, b) => a - b); return v[v.length >> 1]; };
console.log(rows[0].map((_, i) => med(i)).join("\t"));
server.close();
