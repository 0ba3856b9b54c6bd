// The browser test's phones and tablets: a phone's screen (390 × 844, touch, 2 device pixels
// per CSS pixel) and a portrait tablet's (820 × 1180, touch), each one page. In each, every
// mode of the registry is checked through the app's state probe
// (#app-state) (the first picked in the top bar's menu of modes, whose items lie inside the
// viewport; the others opened by their links): the narrow layout; the canvas inside the
// viewport, covering at least a third of it; the step button (or the mode's main action) inside the viewport, and a tap on it
// works (a trial appears, or the mode runs again; a tap on the gain map's canvas learns its
// cell in Learning; the comparison, which has none, opens its drawer); no horizontal
// overflow of the page; a two-finger pinch changes the canvas's zoom (the 3-D view's in
// handwriting and Your arm). In Learning: the drawer opens and a drag of its κ slider
// changes κ, and the greeting of a first open plays. On the phone: the narrow layout of
// Learning and of Reaching against web/snapshots/phone_learning.png and phone_reach.png.
import { PNG } from "pngjs";
import { join } from "node:path";
import { here, launchHiDpi, devices, matchesReference, stateProbe } from "./harness.mjs";

const snapshots = join(here, "snapshots");
const centre = (r) => [r[0] + r[2] / 2, r[1] + r[3] / 2];

/// Runs the checks against the page server at `base`: the phone in a browser of its own
/// (2 device pixels per CSS pixel), the tablet in `browser` (1, a quarter of the pixels
/// SwiftShader draws at 2); `fail(msg)` throws; what was measured goes into `results`.
export async function narrowChecks(base, browser, results, fail) {
  const hidpi = await launchHiDpi();
  try {
    for (const [name, b, dev] of [["phone", hidpi, devices.phone], ["tablet", browser, { ...devices.tablet, deviceScaleFactor: 1 }]]) {
      const t0 = Date.now();
      await onDevice(b, base, name, dev, results, fail);
      results[`${name}_checks_ms`] = Date.now() - t0;
    }
  } finally {
    await hidpi.close();
  }
}

async function onDevice(browser, base, name, dev, results, fail) {
  const context = await browser.newContext(dev);
  const page = await context.newPage();
  const problems = [];
  page.on("console", (m) => { if (m.type() === "error") problems.push("console error: " + m.text()); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  const cdp = await context.newCDPSession(page);
  const { width: W, height: H } = dev.viewport;
  const where = (what) => `${name} (${W} × ${H}), ${what}`;

  const { probe, waitFor } = stateProbe(page, problems, (m) => fail(where(m)), async () => {
    await page.screenshot({ path: join(snapshots, `${name}.fail.png`) });
    return ` (the page: ${name}.fail.png)`;
  });
  const inside = (r) => r && r[0] >= -0.5 && r[1] >= -0.5 && r[0] + r[2] <= W + 0.5 && r[1] + r[3] <= H + 0.5;
  // Fingers through the DevTools protocol (playwright taps, but instantly, and does not
  // pinch or drag).
  const touch = (type, points) => cdp.send("Input.dispatchTouchEvent", {
    type, touchPoints: points.map(([x, y], id) => ({ x, y, id })),
  });
  // A tap as a finger's: the finger down for a frame of the app's at least (a press and a
  // release in one frame, and the pointer gone after them, is not a click to egui).
  const tapAt = async (x, y) => {
    const before = (await probe()).frames;
    await touch("touchStart", [[x, y]]);
    const t0 = Date.now();
    while ((await probe()).frames < before + 2 && Date.now() - t0 < 2000) await page.waitForTimeout(20);
    await page.waitForTimeout(60);
    await touch("touchEnd", []);
  };
  const tap = (r) => tapAt(...centre(r));
  const pinch = async (x, y) => {
    await touch("touchStart", [[x - 20, y], [x + 20, y]]);
    for (let k = 1; k <= 8; k++) {
      await touch("touchMove", [[x - 20 - 6 * k, y], [x + 20 + 6 * k, y]]);
      await page.waitForTimeout(30);
    }
    await touch("touchEnd", []);
  };
  const drag = async (x0, y, x1) => {
    await touch("touchStart", [[x0, y]]);
    for (let k = 1; k <= 10; k++) {
      await touch("touchMove", [[x0 + ((x1 - x0) * k) / 10, y]]);
      await page.waitForTimeout(30);
    }
    await touch("touchEnd", []);
  };
  const noOverflow = async (what) => {
    const o = await page.evaluate(() => [document.documentElement.scrollWidth, document.body.scrollWidth, innerWidth]);
    if (Math.max(o[0], o[1]) > o[2]) fail(`${where(what)}: the page overflows: ${o[0]}, ${o[1]} > ${o[2]}`);
  };
  // The layout every mode shares: narrow, the canvas and the drawer's button inside the
  // viewport, the canvas a third of it at least.
  const layout = async (s, what) => {
    if (!s.narrow) fail(`${where(what)}: not the narrow layout`);
    const c = s.mode === "learning" ? s.canvas : s.mode_canvas;
    if (!inside(c)) fail(`${where(what)}: the canvas ${JSON.stringify(c)} is not inside the viewport`);
    if (c[2] * c[3] < (W * H) / 3) fail(`${where(what)}: the canvas ${JSON.stringify(c)} covers less than a third`);
    if (!inside(s.drawer_button)) fail(`${where(what)}: the drawer's button is not inside the viewport`);
    await noOverflow(what);
    return c;
  };
  const pinched = async (s, c, what) => {
    const three = s.zoom3d !== null;
    const before = three ? s.zoom3d : s.zoom;
    if (before === null) fail(`${where(what)}: no zoom reported`);
    await pinch(...centre(c));
    s = await waitFor(`${what}: the pinch's zoom`, (t) => (three ? t.zoom3d : t.zoom) > 1.1 * before, 20000);
    results[`${name}_${s.mode}_pinch`] = +((three ? s.zoom3d : s.zoom) / before).toFixed(2);
    return s;
  };

  // Picks `mode` in the top bar's menu of modes: taps the menu, then its item once the
  // menu has been drawn (its first frame only sizes it); a tap that did not reach the app
  // is tried again, at most five times. Answers the state with the menu's items as they
  // were drawn.
  const pickMode = async (mode, s) => {
    for (let attempt = 1; attempt <= 5; attempt++) {
      if (!inside(s.mode_menu)) fail(where(`the menu of modes ${JSON.stringify(s.mode_menu)} is not inside the viewport`));
      const frames = s.frames;
      await tap(s.mode_menu);
      s = await waitFor("the menu of modes, open", (t) => t.frames >= frames + 2 && t.mode_items[mode], 20000);
      await page.waitForTimeout(300);
      s = await probe();
      const item = s.mode_items[mode];
      if (!item) continue;
      if (!inside(item)) fail(where(`${mode}'s item ${JSON.stringify(item)} is not inside the viewport`));
      const items = s.mode_items;
      await tap(item);
      const t0 = Date.now();
      while (Date.now() - t0 < 3000) {
        s = await probe();
        if (s.mode === mode) return { ...s, mode_items: items };
        await page.waitForTimeout(100);
      }
      results[`${name}_${mode}_menu_retries`] = attempt;
    }
    fail(where(`${mode} was not picked in the menu of modes in 5 attempts`));
  };

  // Learning: a still arm, as a visitor who chose not to be greeted.
  const f0 = Date.now();
  await page.goto(base + `?backend=webgl&notour&${name}`, { waitUntil: "load" });
  let s = await waitFor("the first frame", (s) => s.frames >= 1, 60000);
  results[`${name}_first_frame_ms`] = Date.now() - f0;
  s = await waitFor("a settled layout", (s) => s.frames >= 2 && s.step_button && s.canvas && !s.busy, 60000);
  let c = await layout(s, "learning");
  if (!inside(s.step_button)) fail(where(`"Step one trial" ${JSON.stringify(s.step_button)} is not inside the viewport`));
  await tap(s.step_button);
  s = await waitFor("a tapped trial", (s) => s.trials >= 1 && !s.busy, 60000);
  s = await pinched(s, c, "learning");
  // The drawer: the full panel; a drag of κ's slider re-learns with the new gain.
  await tap(s.drawer_button);
  s = await waitFor("the drawer", (s) => s.drawer && inside(s.kappa_slider), 20000);
  await page.waitForTimeout(300);
  s = await probe();
  const kappa0 = s.kappa;
  const r = s.kappa_slider;
  await drag(r[0] + r[2] * 0.5, r[1] + r[3] / 2, r[0] + r[2] * 0.62);
  s = await waitFor("κ from the drawer", (s) => s.kappa !== kappa0 && !s.busy, 60000);
  results[`${name}_kappa`] = [kappa0, s.kappa];
  await noOverflow("the drawer");
  // A tap beside the drawer closes it.
  await tapAt(W - 12, H / 2);
  s = await waitFor("the drawer closed", (s) => !s.drawer, 20000);

  // The top bar's menu of modes: every mode's item inside the viewport; the first other
  // mode picked in it. The rest are opened by their links (a page load each: a tap in the
  // menu is at times lost in headless chromium, and tried again; see pickMode).
  // NARROW_MODES=compare,handwriting checks only those (when looking into one).
  const only = process.env.NARROW_MODES ? process.env.NARROW_MODES.split(",") : null;
  const others = s.modes.filter((k) => k !== "learning" && (!only || only.includes(k)));
  s = await pickMode(others[0], s);
  for (const k of s.modes) {
    if (!inside(s.mode_items[k])) fail(where(`the menu's item of ${k} ${JSON.stringify(s.mode_items[k])} is not inside the viewport`));
  }
  for (const mode of others) {
    const m0 = Date.now();
    if (s.mode !== mode) {
      const p = mode === "sweep" ? "&p=kappa:1:100:log:6,phi:0.5:50:log:6,10,0.001,final" : "";
      await page.goto(`${base}?backend=webgl&${name}=${mode}#mode=${mode}${p}`, { waitUntil: "load" });
    }
    s = await waitFor(`the ${mode} run`, (s) => s.mode === mode && s.mode_done && s.zoom !== null, 180000);
    if (s.mode_error) fail(where(`${mode}: ${s.mode_error}`));
    c = await layout(s, mode);
    s = await pinched(s, c, mode);
    const runs = s.runs;
    if (s.main_action) {
      // The compact bar's main action runs the mode again (one more trial, new cases).
      if (!inside(s.main_action)) fail(where(`${mode}: its main action ${JSON.stringify(s.main_action)} is not inside the viewport`));
      await tap(s.main_action);
      s = await waitFor(`${mode}: the main action's run`, (s) => s.runs > runs && s.mode_done, 180000);
    } else if (mode === "sweep") {
      // A tap on a cell learns with its gains: Learning shows their trials.
      await tap(c);
      s = await waitFor(`${mode}: the tapped cell learnt`, (s) => s.mode === "learning" && s.trials >= 1, 60000);
    } else if (mode === "compare") {
      // No main action: the drawer has its parameters.
      await tap(s.drawer_button);
      s = await waitFor(`${mode}: the drawer`, (s) => s.drawer, 20000);
      await tapAt(W - 12, H / 2);
      s = await waitFor(`${mode}: the drawer closed`, (s) => !s.drawer, 20000);
    } else {
      // A tap on the canvas moves the target (reaching, the geodesic): a new run.
      await tap(c);
      s = await waitFor(`${mode}: the tapped target's run`, (s) => s.runs > runs && (s.mode_done || s.mode_error), 60000);
    }
    results[`${name}_${mode}_ms`] = Date.now() - m0;
  }

  if (name === "phone") {
    // The reference images of the narrow layout: Learning after 3 tapped trials, the
    // arm at t = 1 s; Reaching as it opens.
    await page.goto(base + "?backend=webgl&still&phoneshot", { waitUntil: "load" });
    s = await waitFor("the still page", (s) => s.frames >= 2 && s.step_button && !s.busy, 60000);
    for (let i = 1; i <= 3; i++) {
      await tap(s.step_button);
      s = await waitFor(`trial ${i} (still)`, (s) => s.trials >= i && !s.busy, 60000);
    }
    await page.waitForTimeout(500);
    let shot = PNG.sync.read(await page.locator("#the_canvas_id").screenshot());
    results.phone_learning_snapshot = await matchesReference(shot, snapshots, "phone_learning", fail);
    await page.goto(base + "?backend=webgl&still&phoneshot=reach#mode=reach", { waitUntil: "load" });
    s = await waitFor("the reaching run (still)", (s) => s.mode === "reach" && s.mode_done, 60000);
    await page.waitForTimeout(500);
    shot = PNG.sync.read(await page.locator("#the_canvas_id").screenshot());
    results.phone_reach_snapshot = await matchesReference(shot, snapshots, "phone_reach", fail);
  }

  // A first open greets the visitor in the narrow layout too: the trials play in turn.
  const g0 = Date.now();
  await page.goto(base + `?backend=webgl&greet=${name}`, { waitUntil: "load" });
  s = await waitFor("the greeting", (s) => s.narrow && s.tour && s.selected >= 1 && s.trials >= 1, 60000);
  await layout(s, "the greeting");
  results[`${name}_greeting_first_trial_ms`] = Date.now() - g0;
  if (problems.length) fail(where(problems.join("\n")));
  await context.close();
}
