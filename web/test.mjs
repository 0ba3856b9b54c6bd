// Browser test of the web build: headless Debian chromium (WebGL2 on SwiftShader)
// driven by playwright-core. Serves web/dist, waits for the first frame, clicks
// "Step one trial" three times, drags the stiffness slider, checks through the app's
// state probe (#app-state, written by the app every frame) that 3 trials ran and the
// gain changed, compares a canvas screenshot with web/snapshots/canvas.png, downloads
// the settings, the canvas PNG and a GIF recording through the Export menu, opens each
// of the registry's other experiments (their keys come from the page's state probe) by
// its link (#mode=reach, …) and waits for its run (handwriting: that its 3-D view is
// drawn), opens the Panda in Your arm by its link and drops a robot file on it, draws a stroke with the mouse (Draw) and checks the arm learns it and its link
// reopens it, opens an SVG through the page's file chooser, checks the greeting of a
// plain first open, checks every mode on a phone's and a tablet's screen (web/narrow.mjs:
// the narrow layout, taps, a pinch, the drawer, web/snapshots/phone_*.png), and fails on
// any console error or page error. Prints the numbers it measured.
//
// Usage: node web/test.mjs   (after web/build.sh; UPDATE_SNAPSHOTS=1 refreshes the reference)
import { readFile, writeFile } from "node:fs/promises";
import { join } from "node:path";
import { PNG } from "pngjs";
import { here, serve, launch, matchesReference, stateProbe } from "./harness.mjs";
import { narrowChecks } from "./narrow.mjs";

const snapshots = join(here, "snapshots");

function fail(msg) {
  console.error("FAIL: " + msg);
  process.exitCode = 1;
  throw new Error(msg);
}

const { server, base } = await serve();
const browser = await launch();

const problems = [];
let results = {};
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
  page.on("console", (m) => { if (m.type() === "error") problems.push("console error: " + m.text()); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));

  const { probe, waitFor } = stateProbe(page, problems, fail);

  const t0 = Date.now();
  // `notour`: a still arm, as a visitor who chose not to be greeted (the greeting of a
  // plain first open is checked at the end).
  await page.goto(base + "?backend=webgl&notour", { waitUntil: "load" });
  let s = await waitFor("the first rendered frame", (s) => s.frames >= 1, 60000);
  results.first_frame_ms = Date.now() - t0;
  // Where the first frame's time goes (ms since the navigation started): the wasm fetched
  // and compiled (its resource entry, then the module's start), the graphics adapter and
  // device set up (eframe calls the app's creator), the canvas renderer's pipelines made,
  // the app made, the first frame laid out.
  results.start_up = await page.evaluate(() => {
    const wasm = performance.getEntriesByType("resource").find((e) => e.name.endsWith(".wasm"));
    const t = window.bernsteinTimes || {};
    const r = (v) => (v === undefined ? null : Math.round(v));
    return {
      wasm_fetched: r(wasm && wasm.responseEnd),
      wasm_started: r(t.wasm_started),
      graphics_ready: r(t.graphics_ready),
      renderer_made: r(t.renderer_made),
      app_made: r(t.app_made),
      first_frame: r(t.first_frame),
    };
  });
  // Let the layout settle (the first frames size the panels).
  s = await waitFor("a settled layout", (s) => s.frames >= 2 && s.step_button && !s.busy, 60000);
  // Nothing changes, so nothing is painted: idle frames cost nothing.
  {
    await page.waitForTimeout(1000);
    const before = (await probe()).frames;
    await page.waitForTimeout(3000);
    results.idle_frames_in_3s = (await probe()).frames - before;
    if (results.idle_frames_in_3s > 2) fail(`${results.idle_frames_in_3s} frames painted in 3 s with nothing changing`);
  }
  const kappa0 = s.kappa;
  if (!s.step_button || !s.kappa_slider) fail("the app did not report its control rectangles: " + JSON.stringify(s));

  const centre = (r) => [r[0] + r[2] / 2, r[1] + r[3] / 2];
  for (let i = 1; i <= 3; i++) {
    const [x, y] = centre(s.step_button);
    await page.mouse.click(x, y);
    s = await waitFor(`trial ${i}`, (s) => s.trials >= i && !s.busy, 60000);
  }
  if (s.trials !== 3) fail(`expected 3 trials after 3 clicks, the app reports ${s.trials}`);

  // Drag the stiffness slider (logarithmic, 0.5 … 500 N/m) from its middle a little to
  // the right: κ grows to a few tens of N/m, still stable at dt = 1 ms.
  const r = s.kappa_slider;
  const y = r[1] + r[3] / 2;
  await page.mouse.move(r[0] + r[2] * 0.5, y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(r[0] + r[2] * (0.5 + 0.008 * k), y);
  await page.mouse.up();
  // "Re-learn from scratch when a setting changes" is on: the 3 trials are learnt again.
  s = await waitFor("the new gain, re-learnt", (s) => s.kappa !== kappa0 && s.trials === 3 && !s.busy, 60000);
  results.kappa_before = kappa0;
  results.kappa_after = s.kappa;
  if (!s.hash.includes("kappa=")) fail("the URL does not carry the gain: " + s.hash);

  // Frame time while the arm plays (the app measures its own frames).
  await page.waitForTimeout(1500);
  s = await probe();
  results.frame_ms = s.frame_ms;
  results.trials = s.trials;
  // And counted: frames painted over 4 s of wall time (steadier than the app's average).
  const counted = async () => {
    const a = (await probe()).frames, t = Date.now();
    await page.waitForTimeout(4000);
    const b = (await probe()).frames;
    return b > a ? +((Date.now() - t) / (b - a)).toFixed(1) : null;
  };
  results.frame_ms_counted = await counted();

  // The floor this rasteriser allows: the smallest eframe app (one panel, one label)
  // repainting every frame, in the same browser, measured the same way.
  await page.goto(base + "?backend=webgl&floor", { waitUntil: "load" });
  await waitFor("the floor app's frames", (f) => f.frames >= 30, 60000);
  await page.waitForTimeout(1500);
  const floor = await probe();
  results.floor_frame_ms = floor.frame_ms;
  results.frame_over_floor = floor.frame_ms > 0 ? +(results.frame_ms / floor.frame_ms).toFixed(2) : null;
  results.floor_frame_ms_counted = await counted();
  results.counted_over_floor = results.frame_ms_counted && results.floor_frame_ms_counted
    ? +(results.frame_ms_counted / results.floor_frame_ms_counted).toFixed(2) : null;

  // Canvas screenshot against the reference. Reset to a known state first: reload the
  // paper preset, 3 trials, no animation, so the image does not depend on timing.
  await page.goto(base + "?backend=webgl&still", { waitUntil: "load" });
  s = await waitFor("first frame after reload", (s) => s.frames >= 2 && s.step_button && !s.busy, 60000);
  for (let i = 1; i <= 3; i++) {
    const [x, y] = centre(s.step_button);
    await page.mouse.click(x, y);
    s = await waitFor(`trial ${i} (still)`, (s) => s.trials >= i && !s.busy, 60000);
  }
  await page.mouse.move(1, 1);
  await page.waitForTimeout(500);
  const shot = PNG.sync.read(await page.locator("#the_canvas_id").screenshot());
  results.snapshot_differing = await matchesReference(shot, snapshots, "canvas", fail);

  // Export: the menu's "Settings TOML" downloads the settings (a Blob and an anchor; the
  // download event of the page), the preset file of these settings.
  {
    // Like waitFor, but answers null at the time-out instead of failing.
    const waitUpTo = async (pred, timeoutMs) => {
      const t0 = Date.now();
      for (;;) {
        const s = await probe();
        if (s && pred(s)) return s;
        if (problems.length) fail(problems.join("\n"));
        if (Date.now() - t0 > timeoutMs) return null;
        await page.waitForTimeout(50);
      }
    };
    // Opens the Export menu and clicks its item `key`; answers the download it starts
    // (a promise, in an object: an async function's promise would wait for it). The
    // probe says how many frames the menu has been open (its first frame only sizes it)
    // and how many items the app acted on, so a click that did not reach the app is seen
    // and the menu opened and clicked again, at most three times; what each attempt saw
    // is reported.
    results.export_clicks = {};
    const clickExport = async (key, timeoutMs) => {
      const seen = (results.export_clicks[key] = []);
      for (let attempt = 1; ; attempt++) {
        if (attempt > 3) fail(`${key}: no click on the Export menu reached the app in 3 attempts (${seen.join("; ")}); state ${JSON.stringify(await probe())}`);
        // The app paints on input only: a move of the pointer (onto the Export button) paints
        // a frame, so that the probe says whether the menu is still open (an item closes it
        // in the frame after its click).
        let st = await probe();
        const focused = await page.evaluate(() => document.hasFocus());
        const [hx, hy] = centre(st.export_button);
        await page.mouse.move(hx + (attempt % 2 ? 1 : -1), hy);
        st = (await waitUpTo((s) => s.frames > st.frames, 5000)) || (await probe());
        if (st.export_menu === 0) {
          const [bx, by] = centre(st.export_button);
          await page.mouse.click(bx, by);
        }
        // The pointer on the item paints the menu's next frame, with the item's place.
        st = await waitUpTo((s) => s.export_menu >= 1 && s[key], 10000);
        if (!st) { seen.push(`menu not open (page focused: ${focused})`); continue; }
        await page.mouse.move(...centre(st[key]));
        st = await waitUpTo((s) => s.export_menu >= 2, 10000);
        if (!st) { seen.push("menu closed before its second frame"); continue; }
        await page.mouse.move(...centre(st[key]));
        await page.waitForTimeout(200);
        st = await probe();
        if (st.export_menu < 2) { seen.push("menu closed on the pointer's move"); continue; }
        const asked = st.export_asked;
        const download = page.waitForEvent("download", { timeout: timeoutMs });
        download.catch(() => {}); // a lost click's wait is dropped
        await page.mouse.click(...centre(st[key]));
        const after = await waitUpTo((s) => s.export_asked > asked, 10000);
        if (after) { seen.push("clicked"); return { download }; }
        const now = await probe();
        seen.push(`click lost (page focused before: ${focused}; menu frames now ${now.export_menu})`);
      }
    };
    const download = await (await clickExport("export_settings", 20000)).download;
    const name = download.suggestedFilename();
    if (name !== "bernstein-learning.toml") fail(`the download is named ${name}`);
    const text = await readFile(await download.path(), "utf8");
    if (!/^\[gains\]$/m.test(text) || !/^stiffness = /m.test(text)) {
      fail("the downloaded settings are not a preset file:\n" + text.slice(0, 400));
    }
    s = await waitFor("the export's note", (s) => s.export_note, 10000);
    if (s.export_note !== "downloaded " + name) fail(`the export says ${s.export_note}`);
    results.export_download = `${name}, ${text.length} bytes`;

    // The canvas as PNG: rendered on the page's own GPU device and read back across
    // frames (the browser cannot block on it), then downloaded.
    const pngDownload = await (await clickExport("export_png", 60000)).download.catch(async (e) => {
      await page.screenshot({ path: "/tmp/webfail.png" });
      fail(`no PNG download: ${e.message}; state ${JSON.stringify(await probe())}`);
    });
    s = await probe();
    const pngName = pngDownload.suggestedFilename();
    if (pngName !== "bernstein-learning-canvas-1x.png") fail(`the PNG download is named ${pngName}`);
    const png = PNG.sync.read(await readFile(await pngDownload.path()));
    const c = s.canvas;
    if (Math.abs(png.width - Math.round(c[2])) > 1 || Math.abs(png.height - Math.round(c[3])) > 1) {
      fail(`the PNG is ${png.width}×${png.height}, the canvas ${c[2]}×${c[3]}`);
    }
    // Not blank: the paper background and darker ink (the arm, the paths).
    let dark = 0;
    for (let i = 0; i < png.data.length; i += 4) if (png.data[i] < 100) dark++;
    if (dark < 500) fail(`the PNG has only ${dark} dark pixels`);
    results.export_png = `${pngName}, ${png.width}×${png.height}, ${dark} dark pixels`;

    // Record GIF: the recording runs time-sliced in the page's frames (a frame rendered
    // and read back per app frame), shows its progress, and is downloaded at the end.
    {
      const g0 = Date.now();
      const gifEvent = (await clickExport("export_gif", 120000)).download;
      s = await waitFor("the recording's progress", (s) => s.gif_progress !== null && s.gif_progress > 0, 60000);
      const gif = await gifEvent;
      if (gif.suggestedFilename() !== "bernstein-learning.gif") fail(`the GIF is named ${gif.suggestedFilename()}`);
      const bytes = await readFile(await gif.path());
      if (bytes.subarray(0, 6).toString("latin1") !== "GIF89a") fail("the download is not a GIF");
      results.export_gif = `${bytes.length} bytes in ${Date.now() - g0} ms`;
    }
  }

  // Every experiment of the registry (the page lists their keys) runs in the page
  // (time-sliced, no threads): open each but learning (tested above) by its link.
  const keys = s.modes;
  if (!Array.isArray(keys) || !keys.includes("learning") || keys.length < 2) {
    fail(`the page lists no registry of modes: ${JSON.stringify(keys)}`);
  }
  results.modes = {};
  for (const mode of keys.filter((k) => k !== "learning")) {
    const m0 = Date.now();
    // A query of its own, so that each is a new page load and not a fragment change.
    await page.goto(`${base}?backend=webgl&m=${mode}#mode=${mode}`, { waitUntil: "load" });
    s = await waitFor(`the ${mode} run`, (s) => s.mode === mode && (s.mode_done || s.mode_error), 180000);
    if (s.mode_error) fail(`${mode}: ${s.mode_error}`);
    results.modes[mode] = Date.now() - m0;
    if (mode === "compare" || mode === "sweep") {
      // The comparison's 1000 rollouts per learner and seed, and the gain map's cells,
      // come in time-sliced: the wall time against the time spent computing (the rest is
      // the page's painting).
      const t = s.mode_timing;
      if (!Array.isArray(t) || !(t[1] > 0)) fail(`${mode}: no timing: ${JSON.stringify(t)}`);
      results[`${mode}_wall_s`] = t[0];
      results[`${mode}_compute_s`] = t[1];
      results[`${mode}_wall_over_compute`] = t[0] / t[1];
    }
    if (mode === "handwriting") {
      // The 3-D view (its own depth pass, copied into egui's) is drawn: on its left part
      // the arm's links are far darker than the pale background.
      await page.waitForTimeout(300);
      const shot = PNG.sync.read(await page.locator("#the_canvas_id").screenshot());
      const r = s.mode_canvas;
      if (!r) fail("handwriting: no canvas probe");
      let dark = 0, all = 0;
      for (let y = Math.ceil(r[1]); y < r[1] + r[3] && y < shot.height; y += 2) {
        for (let x = Math.ceil(r[0]); x < r[0] + 0.6 * r[2] && x < shot.width; x += 2) {
          const i = 4 * (y * shot.width + x);
          all++;
          if (shot.data[i] < 200 && shot.data[i + 1] < 210) dark++;
        }
      }
      results.handwriting_3d_dark_fraction = dark / Math.max(all, 1);
      if (dark / Math.max(all, 1) < 0.03) {
        await writeFile(join(snapshots, "handwriting.actual.png"), PNG.sync.write(shot));
        fail(`handwriting: the 3-D view looks empty (${dark} of ${all} samples dark); wrote handwriting.actual.png`);
      }
    }
  }

  // Your arm: the Panda by its link, then a robot description dropped onto the canvas
  // (the browser hands the page the file's bytes): the arm of the file learns instead.
  {
    const a0 = Date.now();
    await page.goto(`${base}?backend=webgl&m=armpanda#mode=arm&robot=panda`, { waitUntil: "load" });
    s = await waitFor("the Panda", (s) => s.mode === "arm" && (s.mode_done || s.mode_error), 180000);
    if (s.mode_error) fail(`arm (panda): ${s.mode_error}`);
    if (!s.hash.includes("panda")) fail("the Panda was not opened from its link: " + s.hash);
    results.arm_panda_ms = Date.now() - a0;
    // The 3-link planar arm with its elbow and wrist bent at q = 0: a file of the user's
    // whose default posture (every joint at 0) is not stretched out.
    const urdf = (await readFile(join(here, "..", "assets", "robots", "planar3.urdf"), "utf8"))
      .replaceAll('<origin xyz="0.28 0 0" rpy="0 0 0"/>', '<origin xyz="0.28 0 0" rpy="0 0 1.2"/>');
    if (!urdf.includes('rpy="0 0 1.2"')) fail("planar3.urdf has no elbow origin to bend");
    const d0 = Date.now();
    await page.evaluate((text) => {
      const canvas = document.getElementById("the_canvas_id");
      const dt = new DataTransfer();
      dt.items.add(new File([text], "my-arm.urdf", { type: "application/xml" }));
      for (const type of ["dragenter", "dragover", "drop"]) {
        canvas.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
      }
    }, urdf);
    // An arm from a file has no link (its text is not in it): the Panda's leaves the fragment.
    s = await waitFor("the dropped arm", (s) => s.mode === "arm" && !s.hash.includes("panda") && (s.mode_done || s.mode_error), 180000);
    if (s.mode_error) fail(`arm (dropped file): ${s.mode_error}`);
    results.arm_dropped_file_ms = Date.now() - d0;
  }

  // The 32 × 32 gain map (10 240 trials), time-sliced: its wall time against its computing.
  await page.goto(`${base}?backend=webgl&m=sweep32#mode=sweep&p=kappa:1:100:log:32,phi:0.5:50:log:32,10,0.001,final`, { waitUntil: "load" });
  s = await waitFor("the 32 × 32 gain map", (s) => s.mode === "sweep" && (s.mode_done || s.mode_error), 300000);
  if (s.mode_error) fail(`sweep 32 × 32: ${s.mode_error}`);
  if (!s.hash.includes("log:32")) fail("the 32 × 32 gain map was not opened from its link: " + s.hash);
  if (!Array.isArray(s.mode_timing)) fail("sweep 32 × 32: no timing");
  results.sweep32_wall_s = s.mode_timing[0];
  results.sweep32_compute_s = s.mode_timing[1];
  results.sweep32_wall_over_compute = s.mode_timing[0] / s.mode_timing[1];

  // Write your own: Draw on the canvas, one stroke with the mouse; the arm learns it at
  // once, and the link reopens the drawn curve.
  await page.goto(base + "?backend=webgl&notour&draw", { waitUntil: "load" });
  s = await waitFor("the learning canvas", (s) => s.frames >= 2 && s.draw_button && s.canvas && !s.busy, 60000);
  {
    const [x, y] = centre(s.draw_button);
    await page.mouse.click(x, y);
  }
  await page.waitForTimeout(300);
  const c = s.canvas;
  // A loop near the α (the camera fits the arm; the α is up and left of the middle).
  const cx = c[0] + c[2] * 0.45, cy = c[1] + c[3] * 0.33;
  const d0 = Date.now();
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let k = 1; k <= 24; k++) {
    const a = (k / 24) * 2 * Math.PI;
    await page.mouse.move(cx + 40 * Math.sin(a), cy + 25 * (1 - Math.cos(a)));
  }
  await page.mouse.up();
  s = await waitFor("the drawn curve, learnt", (s) => s.curve === "strokes" && s.trials >= 1, 60000);
  results.draw_to_first_trial_ms = Date.now() - d0;
  if (!s.hash.includes("curve=")) fail("the link does not carry the drawn curve: " + s.hash);
  s = await waitFor("the drawn curve's trials", (s) => s.trials >= 10 && !s.busy, 90000);
  const drawnHash = s.hash;

  // Or open a file: the page's file chooser reads an SVG path in the page. The button is
  // below the fold of the left panel at 1280×720: a taller page shows it (and a wheel
  // scrolls the panel if it is still below); click it once its place has settled.
  await page.setViewportSize({ width: 1280, height: 1100 });
  const settled = async () => {
    let last = null;
    for (let i = 0; i < 60; i++) {
      const p = await probe();
      const r = JSON.stringify(p && p.open_file_button);
      if (p && p.open_file_button && r === last) return p;
      last = r;
      await page.waitForTimeout(250);
    }
    fail("the 'Open a curve file…' button did not settle: " + last);
  };
  s = await settled();
  for (let k = 0; k < 4 && s.open_file_button[1] + s.open_file_button[3] > 1080; k++) {
    await page.mouse.move(150, 600);
    await page.mouse.wheel(0, 600);
    await page.waitForTimeout(500);
    s = await settled();
  }
  {
    const [x, y] = centre(s.open_file_button);
    await page.mouse.move(x, y);
    await page.waitForTimeout(400);
    // Listening first lets playwright take over the chooser before the app opens it (it
    // does so a frame after the click).
    const chooserEvent = page.waitForEvent("filechooser", { timeout: 30000 });
    await page.waitForTimeout(500);
    await page.mouse.click(x, y);
    const chooser = await chooserEvent;
    await chooser.setFiles({
      name: "wave.svg",
      mimeType: "image/svg+xml",
      buffer: Buffer.from('<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 C 10 -20 30 -20 40 0 S 70 20 80 0"/></svg>'),
    });
  }
  s = await waitFor("the opened SVG, learnt", (s) => s.hash !== drawnHash && s.hash.includes("curve=") && !s.busy && s.trials >= 1, 60000);

  await page.setViewportSize({ width: 1280, height: 720 });
  await page.goto(`${base}?backend=webgl&notour&reopen${drawnHash}`, { waitUntil: "load" });
  s = await waitFor("the drawn curve from its link", (s) => s.frames >= 2 && s.curve === "strokes", 60000);
  if (s.hash !== drawnHash) fail(`the link did not reopen the same curve:\n${drawnHash}\n${s.hash}`);

  // A link into another world: a true arm 20 % heavier than the model and noisy sensors.
  // The link's settings are taken, trials learn, and the link carries them on.
  const worldHash = "#preset=paper-alpha&plant=mass%3D%2B20%25&nx=0.0001&nseed=3";
  await page.goto(`${base}?backend=webgl&notour&world${worldHash}`, { waitUntil: "load" });
  s = await waitFor("the true arm from its link", (s) => s.frames >= 2 && s.step_button && !s.busy, 60000);
  if (s.plant !== "mass=+20%") fail(`the link's plant error was not taken: ${JSON.stringify(s.plant)}`);
  {
    const [x, y] = centre(s.step_button);
    await page.mouse.click(x, y);
    s = await waitFor("a trial of the true arm", (s) => s.trials >= 1 && !s.busy, 60000);
    if (s.error) fail("the true arm's trial failed: " + s.error);
    if (!s.hash.includes("plant=mass%3D%2B20%25") || !s.hash.includes("nx=0.0001")) {
      fail("the URL does not carry the world: " + s.hash);
    }
  }

  // Editing the fragment in the address bar opens it (the page follows "hashchange").
  await page.evaluate(() => { location.hash = "#preset=paper-alpha&kappa=20"; });
  s = await waitFor("the edited fragment, opened", (s) => s.frames >= 2 && s.kappa === 20 && !s.busy, 60000);
  if (s.plant !== "none") fail(`the edited fragment kept the old world: ${JSON.stringify(s.plant)}`);

  // A plain first open greets the visitor: the paper's 10 trials are learnt in the
  // background and played in turn, trial 1 first.
  const g0 = Date.now();
  await page.goto(base + "?backend=webgl&greet", { waitUntil: "load" });
  s = await waitFor("the greeting's first trial", (s) => s.tour && s.selected === 1 && s.trials >= 1, 60000);
  s = await waitFor("the greeting's 10 trials, trial 2 shown", (s) => s.trials >= 10 && s.selected >= 2, 60000);
  results.greeting_ms = Date.now() - g0;

  // Phones and tablets, in a browser of their own (web/narrow.mjs).
  {
    const n0 = Date.now();
    await narrowChecks(base, browser, results, fail);
    results.narrow_checks_ms = Date.now() - n0;
  }

  // The app's own timing of the paper experiment in the page.
  await page.goto(base + "?backend=webgl&bench", { waitUntil: "load" });
  await waitFor("bench", () => true, 60000);
  const benchLine = await page.locator("#bench").textContent();
  results.bench = benchLine;
  if (problems.length) fail(problems.join("\n"));
} finally {
  await browser.close();
  server.close();
}
console.log(JSON.stringify(results, null, 2));
console.log("1 passed, 0 failed");
