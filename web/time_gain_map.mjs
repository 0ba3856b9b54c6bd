// Times the gain map in the page: opens the app on a κ × Φ map of 32 × 32 cells of the
// paper's 10 trials (by its link) in headless Debian chromium and waits until every cell
// is filled. Prints the seconds it took. A measurement, not a test.
//
// Usage: node web/time_gain_map.mjs [COUNT]   (after web/build.sh; COUNT cells a side, 32)
import { serve, launch } from "./harness.mjs";

const { server, base } = await serve();
const browser = await launch();
const problems = [];
const n = Number(process.argv[2] || 32);
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  const link = `#mode=sweep&p=kappa:1:100:log:${n},phi:0.5:50:log:${n},10,0.0001,final`;
  const t0 = Date.now();
  await page.goto(`${base}?backend=webgl&notour${link}`, { waitUntil: "load" });
  for (;;) {
    const t = await page.locator("#app-state").textContent();
    const s = t ? JSON.parse(t) : null;
    if (s && s.mode === "sweep" && (s.mode_done || s.mode_error)) {
      if (s.mode_error) throw new Error(s.mode_error);
      break;
    }
    if (problems.length) throw new Error(problems.join("\n"));
    if (Date.now() - t0 > 900000) throw new Error("the map did not fill in 15 minutes");
    await page.waitForTimeout(200);
  }
  console.log(`gain map ${n} × ${n} cells of 10 trials in the page: ${((Date.now() - t0) / 1000).toFixed(1)} s`);
} finally {
  await browser.close();
  server.close();
}
