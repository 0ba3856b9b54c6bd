// Where a frame's time goes in the page: opens the app as a first-time visitor (it learns
// the paper's trials and plays them) and the floor app (`?floor`) in headless Debian
// chromium (WebGL2 on SwiftShader, 1280 × 720), records a 4 s Chrome trace of each and
// prints, per frame: the wall time, the GPU process's SwapBuffers (where SwiftShader
// draws what the page sent) and the page's requestAnimationFrame callback (egui's layout,
// tessellation and the WebGL calls). A measurement, not a test.
//
// Usage: node web/frame_profile.mjs [QUERY…]   (after web/build.sh; default "?backend=webgl"
// and "?backend=webgl&floor")
import { serve, launch } from "./harness.mjs";

const { server, base } = await serve();
const browser = await launch();
const queries = process.argv.length > 2 ? process.argv.slice(2) : ["?backend=webgl", "?backend=webgl&floor"];
try {
  for (const q of queries) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
    const probe = async () => JSON.parse((await page.locator("#app-state").textContent()) || "null");
    await page.goto(base + q, { waitUntil: "load" });
    for (let i = 0; i < 1200; i++) {
      const s = await probe();
      if (s && s.frames > 5) break;
      await page.waitForTimeout(50);
    }
    await page.waitForTimeout(3000);
    await browser.startTracing(page, { categories: ["devtools.timeline", "gpu", "viz", "toplevel"] });
    const a = (await probe()).frames, t = Date.now();
    await page.waitForTimeout(4000);
    const b = (await probe()).frames, wall = Date.now() - t;
    const trace = JSON.parse((await browser.stopTracing()).toString());
    const events = trace.traceEvents || trace;
    const mean = (name) => {
      const e = events.filter((x) => x.ph === "X" && x.name === name);
      return e.length ? (e.reduce((s, x) => s + x.dur, 0) / e.length / 1000).toFixed(1) : "–";
    };
    const frame = b > a ? (wall / (b - a)).toFixed(1) : "–";
    console.log(`${q}: ${frame} ms a frame (${b - a} frames in ${wall} ms); ` +
      `SwapBuffers ${mean("SkiaOutputSurfaceImplOnGpu::SwapBuffers")} ms, ` +
      `animation frame ${mean("FireAnimationFrame")} ms`);
    await page.close();
  }
} finally {
  await browser.close();
  server.close();
}
