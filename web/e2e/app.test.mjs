// Browser end-to-end test of the web app, run by `cargo xtask test` (and `cargo xtask e2e`).
//
// Serves DIST (the web build) on a free port, opens it in Debian's Chromium through
// playwright-core (never a downloaded browser), and checks what a user and a course page rely
// on: the page loads without console errors, the canvas is drawn, window.pickmilp loads a
// scene and solves it to a verified plan (microlp, and HiGHS in WebAssembly on the default
// scene), the page keeps animating while a long solve runs in the worker, a malformed scene
// throws without killing the page,
// a reload restores the work and share links open their scene, and examples/embed.html drives
// the app from a page of its own; the printed Hard model's refused plan is inspectable but
// never handed out, and compare()'s numbers and a solve's equal the CLI's (PICKMILP_CLI, by
// default target/debug/pickmilp). Listeners that call the API from inside their call leave the
// app painting and answering; cancel() after the fast mode's first plan resolves with that
// plan; after an internal error (a panic asked for in the debug build) every call throws
// instead of answering from stale state. Screenshots go to OUT for a human to look at.
//
// usage: node web/e2e/app.test.mjs DIST OUT [SCENE...]
// (SCENE: files to load through loadScene; by default the bundled and the tests' scenes)

import { readFile, readdir, mkdir, writeFile } from 'node:fs/promises';
import { spawnSync } from 'node:child_process';
import { join, resolve } from 'node:path';
import { PNG } from 'pngjs';
import { serve, launch, openApp } from './browser.mjs';

const [dist, out, ...corpus] = process.argv.slice(2);
if (!dist || !out) {
  console.error('usage: node web/e2e/app.test.mjs DIST OUT [SCENE...]');
  process.exit(2);
}
const here = new URL('.', import.meta.url).pathname;
const root = resolve(here, '..', '..');
if (corpus.length === 0) {
  for (const dir of ['crates/pickmilp/scenes', 'tests/scenes']) {
    const names = await readdir(join(root, dir)).catch(() => []);
    corpus.push(...names.filter((n) => n.endsWith('.json')).sort().map((n) => join(root, dir, n)));
  }
}
const server = await serve(dist);
const url = server.url;

const failures = [];
/** Two optima of the same model by two builds of HiGHS: equal within the MIP gap (1e-4, relative). */
const close = (a, b) => typeof a === 'number' && typeof b === 'number' && Math.abs(a - b) <= 1e-4 * Math.max(1, Math.abs(a), Math.abs(b));
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

/** Distinct colours in a PNG screenshot (sampled), and whether any pixel is orange (a delivery). */
function analyse(buffer) {
  const png = PNG.sync.read(buffer);
  const colours = new Set();
  let orange = 0;
  for (let y = 0; y < png.height; y += 5) {
    for (let x = 0; x < png.width; x += 5) {
      const i = (y * png.width + x) * 4;
      const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      colours.add((r << 16) | (g << 8) | b);
      if (r > 180 && g > 90 && g < 190 && b < 110) orange += 1;
    }
  }
  return { colours: colours.size, orange };
}

await mkdir(out, { recursive: true });
const { context, page } = await launch();
const consoleErrors = [];
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(`uncaught: ${e.message}`));

try {
  await openApp(page, url);
  check(typeof (await page.evaluate(() => window.pickmilp.version)) === 'string', 'window.pickmilp is set with a version');
  const declarations = await page.evaluate(async () => (await fetch('pickmilp.d.ts')).text());
  check(declarations.includes('interface PickmilpApi') && declarations.includes('cancel(): void'), 'the web build ships the TypeScript declarations of the JS API');
  await page.waitForTimeout(1500);
  const first = await page.screenshot({ path: join(out, 'loaded.png') });
  const loaded = analyse(first);
  check(loaded.colours > 40 && loaded.orange > 10, `the canvas is drawn (${loaded.colours} colours, ${loaded.orange} orange samples)`);

  // scene() returns the app's scene, which takes a loaded one at its next frame: the scene
  // changes only if the app really took it.
  const sceneName = () => page.evaluate(() => JSON.parse(window.pickmilp.scene()).name);
  const appTakes = async (name) => {
    try {
      await page.waitForFunction((n) => JSON.parse(window.pickmilp.scene()).name === n, name, { timeout: 10_000 });
      return true;
    } catch { return false; }
  };
  const oneDelivery = await readFile(join(root, 'crates/pickmilp/scenes/one-delivery.json'), 'utf8');
  const defaultName = await sceneName();
  check(defaultName !== JSON.parse(oneDelivery).name, `the page starts with another scene (${defaultName})`);
  await page.evaluate((json) => window.pickmilp.loadScene(json), oneDelivery);
  check(await appTakes(JSON.parse(oneDelivery).name), 'loadScene replaces the app\'s scene and scene() returns it');

  // Events: listeners of `progress` and `plan` hear the solve; an unknown event throws.
  await page.evaluate(() => {
    window.heard = { progress: 0, plans: [] };
    window.pickmilp.on('progress', (p) => { if (typeof p.seconds === 'number') window.heard.progress += 1; });
    window.heardPlan = (plan) => window.heard.plans.push(plan);
    window.pickmilp.on('plan', window.heardPlan);
  });
  const badEvent = await page.evaluate(() => { try { window.pickmilp.on('nope', () => {}); return null; } catch (e) { return e.message; } });
  check(badEvent !== null && badEvent.includes("unknown event 'nope'"), `on() refuses an unknown event (${badEvent})`);
  const run = await page.evaluate(async () => JSON.parse(await window.pickmilp.solve({ solver: 'microlp', timeLimitSecs: 60 })));
  const current = await page.evaluate(() => window.pickmilp.plan());
  const heard = await page.evaluate(() => ({ progress: window.heard.progress, plans: window.heard.plans.map((p) => [p.verified, p.objective]) }));
  check(heard.plans.length >= 1 && heard.plans.every(([v]) => v === true)
    && heard.plans[heard.plans.length - 1][1] === run.objective,
    `plan listeners hear each verified plan, the last is the result (${heard.plans.length} plan events)`);
  const objects = await page.evaluate(() => ({ scene: window.pickmilp.sceneObject().name, plan: window.pickmilp.planObject().objective, text: JSON.parse(window.pickmilp.plan()).objective }));
  check(objects.scene === JSON.parse(oneDelivery).name && objects.plan === objects.text, 'sceneObject() and planObject() are the scene and the plan as objects');
  check(run.verified === true && run.status === 'optimal', `solve() resolves with a verified optimal plan (status ${run.status}, verified ${run.verified})`);
  check(run.steps.length > 0, 'the plan has its steps');
  check(current !== null && JSON.parse(current).objective === run.objective, 'plan() returns the plan the app shows');

  // Listeners that use the API from inside their call: a plan and a progress listener call
  // every function that answers at once, one listener takes itself back with off() and adds
  // another with on(). The app must go on painting and answering, the solve's promise must
  // resolve, and each listener must see the state of the frame that called it.
  await page.evaluate(() => {
    const api = window.pickmilp;
    window.stress = { plans: [], progress: [], selfOff: 0, added: 0, errors: [] };
    const noop = () => {};
    const callAll = (where) => {
      try {
        const answers = {
          version: api.version, plan: api.plan(), planObject: api.planObject(), scene: api.scene(),
          sceneObject: api.sceneObject(), frames: api.frameCount(), rejection: api.rejection(),
          inspectable: api.inspectRejected(false), settings: api.settings(), status: api.status(),
        };
        // The one call that starts work: once, from inside a listener, its promise kept.
        if (!window.stress.relaxed) {
          window.stress.relaxed = api.relax({ model: 'baseline', solver: 'microlp' })
            .then((r) => r.objective, (e) => `rejected: ${e.message}`);
        }
        api.on('plan', noop); api.off('plan', noop);
        api.on('progress', noop); api.off('progress', noop);
        return answers;
      } catch (e) { window.stress.errors.push(`${where}: ${e.message}`); return null; }
    };
    window.stressPlan = (p) => {
      const a = callAll('plan listener');
      if (a) {
        window.stress.plans.push({ event: p.objective, plan: a.plan && JSON.parse(a.plan).objective,
          object: a.planObject && a.planObject.objective, scene: a.sceneObject.name,
          sceneText: JSON.parse(a.scene).name, frames: a.frames });
      }
    };
    window.stressProgress = () => { const a = callAll('progress listener'); if (a) window.stress.progress.push(a.frames); };
    window.addedByListener = () => { window.stress.added += 1; };
    window.selfOff = () => {
      window.stress.selfOff += 1;
      api.off('plan', window.selfOff);
      api.on('plan', window.addedByListener);
    };
    api.on('plan', window.stressPlan);
    api.on('progress', window.stressProgress);
    api.on('plan', window.selfOff);
  });
  const stressed = await page.evaluate(async (secs) => {
    const limit = () => new Promise((_, reject) => setTimeout(() => reject(new Error(`solve() still pending after ${secs} s`)), secs * 1000));
    const framesBefore = window.pickmilp.frameCount();
    const outcomes = [];
    try {
      // Two solves, of two models: each ends with a new plan, so selfOff (gone after its
      // first call) would be heard twice without its off(), and the listener it added hears
      // the second.
      for (const model of ['hard', 'baseline']) {
        outcomes.push(JSON.parse(await Promise.race([window.pickmilp.solve({ solver: 'microlp', model, timeLimitSecs: 60 }), limit()])));
      }
    } catch (e) { return { error: e.message }; }
    await new Promise((r) => setTimeout(r, 500));
    return { outcomes: outcomes.map((o) => [o.status, o.verified, o.objective]), framesBefore, framesAfter: window.pickmilp.frameCount(),
      scene: JSON.parse(window.pickmilp.scene()).name, plan: JSON.parse(window.pickmilp.plan() || 'null') };
  }, 120).catch((e) => ({ error: e.message }));
  const stress = await page.evaluate(() => window.stress);
  const relaxedInListener = await page.evaluate(async () => await window.stress.relaxed);
  check(typeof relaxedInListener === 'number', `relax() called from inside a listener resolves (${relaxedInListener})`);
  check(stressed.error === undefined && stressed.outcomes.every(([status, verified]) => status === 'optimal' && verified === true),
    `solve() resolves while listeners call the API (${stressed.error || JSON.stringify(stressed.outcomes)})`);
  check(stress.errors.length === 0, `listeners can call every function of the API (${stress.errors.slice(0, 3).join('; ') || 'no error'})`);
  check(stress.plans.length >= 2 && stress.plans.every((p) => p.plan === p.event && p.object === p.event && p.scene === JSON.parse(oneDelivery).name && p.sceneText === p.scene),
    `a plan listener sees the plan and the scene of its own frame through plan(), planObject() and sceneObject() (${stress.plans.length} events)`);
  check(stress.selfOff === 1 && stress.added >= 1, `a listener that calls off() on itself is heard once, the one it adds with on() hears later plans (${stress.selfOff}, ${stress.added})`);
  check(stressed.error === undefined && stressed.framesAfter > stressed.framesBefore && stressed.scene === JSON.parse(oneDelivery).name
    && stressed.plan !== null && stressed.plan.verified === true && stressed.plan.objective === stressed.outcomes[1][2],
    `afterwards the app paints and answers: frames ${stressed.framesBefore} → ${stressed.framesAfter}, scene() is the scene, plan() the verified plan`);

  // solve() options are validated like scenes: a misspelt key is an error, not ignored.
  const misspelt = await page.evaluate(async () => {
    try { await window.pickmilp.solve({ solvr: 'microlp' }); return null; } catch (e) { return e.message; }
  });
  check(misspelt !== null && misspelt.includes("unknown option 'solvr'"), `solve() refuses an unknown option (${misspelt})`);
  // plan() is the plan of the scene on screen only: after an edit, null.
  const moved = JSON.parse(oneDelivery);
  moved.deliveries[0].start[1] += 0.02;
  moved.name = 'one delivery, moved';
  await page.evaluate((scene) => window.pickmilp.loadScene(scene), moved);
  check(await appTakes(moved.name), 'the edited scene is loaded (loadScene takes an object too)');
  check((await page.evaluate(() => window.pickmilp.plan())) === null, 'plan() gives no stale plan after an edit');

  // The page stays live while a solve runs in the worker: three deliveries as built, which
  // microlp cannot prove in 3 s, so the solve lasts until its limit whatever the machine; the
  // page's animation frames and the app's frames must go on meanwhile.
  const three = await readFile(join(root, 'crates/pickmilp/scenes/three-deliveries.json'), 'utf8');
  await page.evaluate((json) => window.pickmilp.loadScene(json), three);
  check(await appTakes(JSON.parse(three).name), 'the three-delivery scene is loaded');
  // At a small viewport: software WebGL's fill rate must not be what is measured.
  const fullSize = page.viewportSize();
  await page.setViewportSize({ width: 320, height: 240 });
  await page.evaluate(() => { window.heard.progress = 0; });
  const live = await page.evaluate(async () => {
    let ticks = 0;
    let done = false;
    const tick = () => { ticks += 1; if (!done) requestAnimationFrame(tick); };
    requestAnimationFrame(tick);
    const framesBefore = window.pickmilp.frameCount();
    const limit = new Promise((_, reject) => setTimeout(() => reject(new Error('solve() still pending after 60 s')), 60_000));
    let status;
    try {
      status = JSON.parse(await Promise.race([window.pickmilp.solve({ solver: 'microlp', timeLimitSecs: 3, fast: false }), limit])).status;
    } catch (e) { status = e.message; }
    done = true;
    return { status, ticks, frames: window.pickmilp.frameCount() - framesBefore };
  });
  if (fullSize) await page.setViewportSize(fullSize);
  // At its limit a solve has a plan not proven optimal or none: any other status (an error,
  // optimal, infeasible) means it did not run as this test needs.
  check(live.status === 'time_limit' || live.status === 'feasible', `the long solve ran to its limit (status ${live.status})`);
  // microlp reports between its slices of branch and bound; the listener hears them, the last
  // one too when it comes with the solve's end.
  const progressHeard = await page.evaluate(() => window.heard.progress);
  check(progressHeard >= 1, `progress listeners hear the reports of a running solve (${progressHeard} reports)`);
  const stressProgress = await page.evaluate(() => ({ heard: window.stress.progress, errors: window.stress.errors }));
  check(stressProgress.heard.length >= 1 && stressProgress.errors.length === 0,
    `a progress listener that calls the API (frameCount() among them) leaves the solve to end (${stressProgress.heard.length} reports)`);
  await page.evaluate(() => {
    for (const [event, listener] of [['plan', window.stressPlan], ['progress', window.stressProgress], ['plan', window.addedByListener]]) {
      window.pickmilp.off(event, listener);
    }
  });
  // off() takes a listener back: the plan listener hears nothing of the next solve.
  await page.evaluate(() => { window.pickmilp.off('plan', window.heardPlan); window.heard.plans = []; });
  // cancel() stops a solve that would run for a minute: as built, microlp has no plan after a
  // second, so the promise rejects saying it was cancelled (with a plan it resolves with
  // status cancelled); without cancel() it would end at its limit, status time_limit.
  const cancelled = await page.evaluate(async () => {
    const pending = window.pickmilp.solve({ solver: 'microlp', timeLimitSecs: 60, fast: false });
    await new Promise((r) => setTimeout(r, 1000));
    window.pickmilp.cancel();
    try {
      return JSON.parse(await pending).status;
    } catch (e) {
      return e.message;
    }
  });
  check(cancelled === 'cancelled' || cancelled.startsWith('cancelled'), `cancel() stops the solve (${cancelled})`);
  check(live.ticks >= 20 && live.frames >= 3, `the page animates while the solve runs (${live.ticks} animation frames, ${live.frames} app frames in 3 s)`);
  await page.waitForTimeout(1200);
  await page.screenshot({ path: join(out, 'solved.png') });

  // A swap through a buffer zone: infeasible without the zone, planned, verified and played
  // with it (the second pick and the set-down are in the plan the page hands out).
  const swap = await readFile(join(root, 'crates/pickmilp/scenes/swap.json'), 'utf8');
  await page.evaluate((json) => window.pickmilp.loadScene(json), swap);
  check(await appTakes(JSON.parse(swap).name), 'loadScene takes a scene with a buffer zone');
  const swapped = await page.evaluate(async () => JSON.parse(await window.pickmilp.solve({ solver: 'highs-wasm', timeLimitSecs: 120 })));
  const swapActions = (swapped.steps || []).map((s) => s.end_effectors[0].action);
  const heardAfterOff = await page.evaluate(() => window.heard.plans.length);
  check(heardAfterOff === 0, `a listener taken back with off() hears no later plan (${heardAfterOff})`);
  check(swapped.verified === true && swapped.status === 'optimal' && swapActions.includes('set_down')
    && swapActions.filter((a) => a === 'pick').length === 3,
    `the swap plans through the buffer zone in the browser (status ${swapped.status}, ${swapActions.filter((a) => a === 'set_down').length} set-down)`);
  const noZone = JSON.parse(swap);
  noZone.buffers = [];
  await page.evaluate((json) => window.pickmilp.loadScene(json), JSON.stringify(noZone));
  const refused = await page.evaluate(async () => JSON.parse(await window.pickmilp.solve({ solver: 'highs-wasm', timeLimitSecs: 60 })));
  check(refused.status === 'infeasible' && (refused.reasons || []).some((r) => r.message.includes('add a buffer zone')),
    `without the zone the swap is infeasible and the reason suggests one (status ${refused.status})`);
  await page.evaluate((json) => window.pickmilp.loadScene(json), swap);
  await appTakes(JSON.parse(swap).name);
  await page.evaluate(async () => window.pickmilp.solve({ solver: 'highs-wasm', timeLimitSecs: 120 }));
  await page.waitForTimeout(2500);
  await page.screenshot({ path: join(out, 'swap-buffer.png') });

  // The printed Hard model on the lift-through preset: its optimum lifts A through B. The
  // refused plan is inspectable (banner, violations) but never a plan: solve() gives it without
  // steps, plan() and planObject() stay null, the plan event stays silent.
  const lift = await readFile(join(root, 'crates/pickmilp/scenes/lift-through.json'), 'utf8');
  await page.evaluate((json) => window.pickmilp.loadScene(json), lift);
  await appTakes(JSON.parse(lift).name);
  const printed = await page.evaluate(async () => {
    window.heard.plans = [];
    window.pickmilp.on('plan', window.heardPlan);
    const plan = JSON.parse(await window.pickmilp.solve({ solver: 'highs-wasm', printedHard: true, timeLimitSecs: 60 }));
    return plan;
  });
  check(printed.verified === false && (printed.steps || []).length === 0,
    `the printed Hard model's plan of lift-through is refused and handed out without steps (verified ${printed.verified}, ${(printed.steps || []).length} steps)`);
  const rejectionBefore = await page.evaluate(() => window.pickmilp.rejection());
  const inspectable = await page.evaluate(() => window.pickmilp.inspectRejected(true));
  await page.waitForTimeout(1500);
  const rejection = await page.evaluate(() => window.pickmilp.rejection());
  const collision = (rejection && rejection.violations || []).find((v) => v.message.includes('A and B collide'));
  check(rejectionBefore !== null && inspectable === true && rejection.inspecting === true && collision !== undefined
    && collision.t !== null && collision.objects.join(',') === 'A,B',
    `the rejected plan is inspected with its collision of A and B at its step (${collision && collision.message})`);
  const handedOut = await page.evaluate(() => ({ plan: window.pickmilp.plan(), object: window.pickmilp.planObject(), events: window.heard.plans.length }));
  check(handedOut.plan === null && handedOut.object === null && handedOut.events === 0,
    `plan(), planObject() and the plan event never carry the rejected plan (${JSON.stringify(handedOut)})`);
  await page.evaluate(() => window.pickmilp.off('plan', window.heardPlan));
  await page.screenshot({ path: join(out, 'rejected-plan.png') });
  await page.evaluate(() => window.pickmilp.inspectRejected(false));

  // The Compare view through compare(): the three models and the printed Hard models in turn,
  // each row's numbers those of the CLI's solve of the same scene (native HiGHS, the same
  // model as built: sizes equal, the same verdict and the same J_time).
  const rows = await page.evaluate(async () => window.pickmilp.compare({ solver: 'highs-wasm', printedHard: true, timeLimitSecs: 60 }));
  check(Array.isArray(rows) && rows.map((r) => r.label).join(',') === 'Baseline,Hard,Hard+Soft,Hard (as printed),Hard+Soft (as printed)',
    `compare() solves the five models in turn (${(rows || []).map((r) => r.label).join(', ')})`);
  const cli = process.env.PICKMILP_CLI || join(root, 'target/debug/pickmilp');
  const liftFile = join(root, 'crates/pickmilp/scenes/lift-through.json');
  const mismatches = [];
  for (const row of rows || []) {
    const planFile = join(out, `compare-${row.model}${row.printedHard ? '-printed' : ''}.json`);
    const args = ['solve', liftFile, '--model', row.model, '--solver', 'highs', '--time-limit', '60', '--out', planFile];
    if (row.printedHard) args.push('--printed-hard');
    const ran = spawnSync(cli, args, { encoding: 'utf8' });
    if (ran.error) { mismatches.push(`${row.label}: cannot run ${cli}: ${ran.error.message}`); continue; }
    if (ran.status === 5) {
      if (row.verified !== false) mismatches.push(`${row.label}: the CLI refused the plan, the app did not`);
      continue;
    }
    if (ran.status !== 0) { mismatches.push(`${row.label}: the CLI exited ${ran.status}`); continue; }
    const plan = JSON.parse(await readFile(planFile, 'utf8'));
    const same = plan.stats.binaries === row.binaries && plan.stats.constraints === row.rows
      && plan.verified === row.verified && Math.abs(plan.j_time - row.jTime) < 1e-6
      && close(plan.objective, row.objective) && close(plan.j_dist, row.jDist);
    if (!same) {
      mismatches.push(`${row.label}: app ${row.binaries}/${row.rows}/${row.jTime}/${row.objective}/${row.jDist}, `
        + `CLI ${plan.stats.binaries}/${plan.stats.constraints}/${plan.j_time}/${plan.objective}/${plan.j_dist}`);
    }
  }
  check((rows || []).length === 5 && mismatches.length === 0, `the comparison's numbers are the CLI's (${mismatches.join('; ') || 'binaries, rows, verdict, J_time, objective and J_dist of every model'})`);
  // Tightness: each model's LP relaxation bound is below its proven optimum, and the whole
  // horizon's binaries are the same for Hard and Hard+Soft and fewer than the Baseline's.
  const asBuilt = (rows || []).slice(0, 3);
  check(asBuilt.every((r) => typeof r.rootLpBound === 'number' && (r.status !== 'optimal' || (r.rootLpBound <= r.objective + 1e-6 && r.rootGap >= 0 && r.rootGap < 1))),
    `compare() gives each model's LP bound and root gap (${asBuilt.map((r) => `${r.label} ${r.rootLpBound}/${r.rootGap}`).join(', ')})`);
  check(asBuilt.length === 3 && asBuilt[1].wholeBinaries === asBuilt[2].wholeBinaries && asBuilt[1].wholeBinaries < asBuilt[0].wholeBinaries,
    `the whole horizon's binaries: Hard = Hard+Soft < Baseline (${asBuilt.map((r) => r.wholeBinaries).join(', ')})`);
  await page.screenshot({ path: join(out, 'compare.png') });

  // HiGHS in WebAssembly, the browser's default solver, on the default two-delivery scene.
  const wallFile = join(root, 'crates/pickmilp/scenes/two-deliveries-wall.json');
  const wall = await readFile(wallFile, 'utf8');
  // cancel() after the fast mode's first plan: on the ring of three microlp shows the
  // constructive plan at once and goes on for far longer than the test waits; the promise
  // resolves with that verified plan, the one on screen, as docs/js-api.md says (status
  // feasible: not proven optimal).
  const ring = await readFile(join(root, 'crates/pickmilp/scenes/ring.json'), 'utf8');
  await page.evaluate((json) => window.pickmilp.loadScene(json), ring);
  check(await appTakes(JSON.parse(ring).name), 'the ring is loaded');
  const early = await page.evaluate(async () => {
    const api = window.pickmilp;
    const pending = api.solve({ solver: 'microlp', timeLimitSecs: 120 });
    const until = performance.now() + 60_000;
    while (api.planObject() === null && performance.now() < until) await new Promise((r) => setTimeout(r, 20));
    const shown = api.planObject();
    api.cancel();
    try {
      const plan = JSON.parse(await pending);
      await new Promise((r) => setTimeout(r, 300));
      return { shown: shown && shown.objective, plan, onScreen: api.planObject() };
    } catch (e) { return { shown: shown && shown.objective, error: e.message }; }
  });
  check(early.error === undefined && early.shown !== null && early.plan.verified === true && early.plan.steps.length > 0
    && early.plan.status === 'feasible' && (early.plan.message || '').includes('cancelled')
    && early.onScreen !== null && early.onScreen.objective === early.plan.objective,
    `cancel() after the fast mode's first plan resolves with the verified plan on screen (${early.error || `status ${early.plan.status}: ${early.plan.message}`})`);
  await page.evaluate((json) => window.pickmilp.loadScene(json), wall);
  // microlp cannot prove it optimal in a few seconds, but it must end with the fast mode's
  // start, verified (it once dropped the start in WebAssembly when its first slice was short).
  const pure = await page.evaluate(async () => JSON.parse(await window.pickmilp.solve({ solver: 'microlp', timeLimitSecs: 4 })));
  check(pure.verified === true && (pure.status === 'feasible' || pure.status === 'optimal'), `microlp ends a short solve of the default scene with a verified plan (status ${pure.status}, verified ${pure.verified})`);
  const highs = await page.evaluate(async () => {
    const started = performance.now();
    const plan = JSON.parse(await window.pickmilp.solve({ solver: 'highs-wasm', timeLimitSecs: 120 }));
    return { plan, seconds: (performance.now() - started) / 1000 };
  });
  console.log(`     highs-wasm: ${highs.plan.status} in ${highs.seconds.toFixed(2)} s, first plan after ${highs.plan.stats.first_plan_seconds}`);
  check(highs.plan.verified === true && highs.plan.status === 'optimal', `highs-wasm solves the default scene to a verified optimum (status ${highs.plan.status})`);
  // The same solve by the CLI (native HiGHS, the fast mode, the model as the app builds it).
  const wallPlanFile = join(out, 'cli-two-deliveries-wall.json');
  const cliRun = spawnSync(cli, ['solve', wallFile, '--solver', 'highs', '--time-limit', '120', '--out', wallPlanFile], { encoding: 'utf8' });
  const cliPlan = cliRun.status === 0 ? JSON.parse(await readFile(wallPlanFile, 'utf8')) : null;
  check(cliPlan !== null && cliPlan.status === highs.plan.status && cliPlan.verified === true
    && cliPlan.stats.binaries === highs.plan.stats.binaries && Math.abs(cliPlan.j_time - highs.plan.j_time) < 1e-6
    && close(cliPlan.objective, highs.plan.objective) && close(cliPlan.j_dist, highs.plan.j_dist),
    `the browser's solve of the default scene is the CLI's (${cliPlan ? `objective ${highs.plan.objective} / ${cliPlan.objective}, J_dist ${highs.plan.j_dist} / ${cliPlan.j_dist}` : `the CLI exited ${cliRun.status}: ${cliRun.stderr || cliRun.error}`})`);
  await page.waitForTimeout(1500);
  await page.screenshot({ path: join(out, 'solved-highs-wasm.png') });

  // The LP relaxation, for the class: below the optimum, a box through the wall that every
  // plan carries it over, drawn in the view in place of the plan (which stays the app's).
  const relaxed = await page.evaluate(async () => await window.pickmilp.relax({ model: 'baseline', solver: 'highs-wasm' }));
  const wallBox = JSON.parse(wall).obstacles[0];
  const throughWall = relaxed.deliveries.flat().some((p) => p.every((c, a) => Math.abs(c - wallBox.center[a]) < wallBox.size[a] / 2));
  check(relaxed.model === 'baseline' && relaxed.objective < highs.plan.objective && throughWall
    && relaxed.pairs.length > 0 && relaxed.pairs.every((p) => p.z.flat().every((z) => z > -1e-6 && z < 1 + 1e-6)),
    `relax() gives the LP relaxation: bound ${relaxed.objective} below the optimum ${highs.plan.objective}, a box through the wall (${throughWall})`);
  const stillPlan = await page.evaluate(() => window.pickmilp.plan());
  check(stillPlan !== null && JSON.parse(stillPlan).objective === highs.plan.objective, 'the relaxation is never a plan: plan() is still the solved plan');
  await page.waitForTimeout(800);
  await page.screenshot({ path: join(out, 'relaxation.png') });
  const relaxedStatus = await page.evaluate(() => window.pickmilp.status());
  check(relaxedStatus.relaxationShown && relaxedStatus.planShown && !relaxedStatus.stalePlanShown,
    `status() says the relaxation is drawn beside the scene's plan (${JSON.stringify(relaxedStatus)})`);
  // Another scene: nothing of the old one stays on screen, and the top bar no longer says
  // "solved".
  await page.evaluate((json) => window.pickmilp.loadScene(json), oneDelivery);
  check(await appTakes(JSON.parse(oneDelivery).name), 'another scene is loaded');
  const replacedStatus = await page.evaluate(() => window.pickmilp.status());
  check(!replacedStatus.planShown && !replacedStatus.stalePlanShown && !replacedStatus.relaxationShown && !replacedStatus.rejectedShown
    && !(replacedStatus.text || '').includes('solved'),
    `after loadScene no result of the scene before is shown (${JSON.stringify(replacedStatus)})`);
  await page.evaluate((json) => window.pickmilp.loadScene(json), wall);
  check(await appTakes(JSON.parse(wall).name), 'the default scene is back');
  const badRelax = await page.evaluate(async () => { try { await window.pickmilp.relax({ model: 'hardest' }); return null; } catch (e) { return e.message; } });
  check(badRelax !== null && badRelax.includes('relax(opts): opts.model'), `relax() refuses a bad option by name (${badRelax})`);


  const malformed = await page.evaluate(() => {
    try { window.pickmilp.loadScene('{"format": "pickmilp-scene/1", "workspace": '); return null; } catch (e) { return String(e.message); }
  });
  check(malformed !== null && malformed.length > 0, `a malformed scene throws (${malformed})`);
  const negative = await page.evaluate((json) => {
    const s = JSON.parse(json); s.deliveries[0].size[0] = -0.05;
    try { window.pickmilp.loadScene(JSON.stringify(s)); return null; } catch (e) { return String(e.message); }
  }, oneDelivery);
  check(negative !== null && negative.includes('deliveries[0].size'), `an invalid scene throws naming the field (${negative})`);

  // Each corpus file is either taken or refused with an error; after each, the API still
  // answers (a wasm panic would leave every later call throwing), and the app's scene is the
  // last one taken.
  let survived = 0;
  const unreadable = [];
  let lastTaken = JSON.parse(wall).name;
  for (const file of corpus) {
    const text = await readFile(file, 'utf8').catch(() => null);
    // A file the test cannot read was not tried: it is a failure, not a survival.
    if (text === null) { unreadable.push(file); continue; }
    const taken = await page.evaluate((t) => { try { window.pickmilp.loadScene(t); return true; } catch { return false; } }, text);
    if (taken) {
      lastTaken = JSON.parse(text).name;
      if (!(await appTakes(lastTaken))) break;
    }
    const alive = await page.evaluate(() => { try { JSON.parse(window.pickmilp.scene()); return true; } catch { return false; } });
    if (!alive) break;
    survived += 1;
  }
  check(corpus.length > 0 && survived === corpus.length && unreadable.length === 0,
    `the page took ${survived} of ${corpus.length} corpus files through loadScene and still answers${unreadable.length ? ` (unreadable: ${unreadable.join(', ')})` : ''}`);

  // The app paints when there is something to paint (egui is reactive): the pointer moving
  // over the canvas is, so an idle app must still paint.
  const before = await page.evaluate(() => window.pickmilp.frameCount());
  for (const [x, y] of [[600, 400], [640, 420], [680, 440]]) await page.mouse.move(x, y);
  await page.waitForTimeout(500);
  const after = await page.evaluate(() => window.pickmilp.frameCount());
  check(after > before, `the page is alive afterwards (frames ${before} → ${after})`);
  const kept = JSON.parse(await page.evaluate(() => window.pickmilp.scene()));
  check(kept.name === lastTaken, `the malformed loads kept the last scene taken (${kept.name})`);
  const errorShown = await page.evaluate(() => getComputedStyle(document.getElementById('pickmilp_error')).display !== 'none');
  check(!errorShown, 'no crash message on the page');
  await page.screenshot({ path: join(out, 'final.png') });

  // The work survives a reload: the app saves every second to local storage.
  const edited = JSON.parse(oneDelivery);
  edited.name = 'edited before a reload';
  edited.deliveries[0].start[1] = 0.05;
  await page.evaluate((json) => window.pickmilp.loadScene(json), JSON.stringify(edited));
  check(await appTakes(edited.name), 'the edited scene is the app\'s');
  await page.waitForTimeout(2500);
  await page.reload();
  await page.waitForFunction(() => window.pickmilp !== undefined, null, { timeout: 180_000 });
  const restored = JSON.parse(await page.evaluate(() => window.pickmilp.scene()));
  check(restored.name === edited.name && restored.deliveries[0].start[1] === 0.05, `a reload restores the scene (${restored.name})`);

  // A share link opens its scene; a broken one keeps the current scene.
  const shared = JSON.parse(oneDelivery);
  shared.name = 'opened from a link';
  const fragment = 'scene=' + Buffer.from(JSON.stringify(shared)).toString('base64url');
  await page.goto(`${url}#${fragment}`);
  await page.waitForFunction(() => window.pickmilp !== undefined, null, { timeout: 180_000 });
  await page.waitForTimeout(300);
  const linked = JSON.parse(await page.evaluate(() => window.pickmilp.scene()));
  check(linked.name === shared.name, 'a share link opens its scene');
  check(!(await page.evaluate(() => location.hash.includes('scene='))), 'the link is consumed, so a reload keeps later edits');
  // A link's settings come with its scene: the model and the solver of a solve without options.
  await page.goto(`${url}#${fragment}&model=baseline&printed-hard=0&solver=microlp&fast=0&time-limit=20`);
  await page.waitForFunction(() => window.pickmilp !== undefined, null, { timeout: 180_000 });
  await page.waitForTimeout(300);
  const linkedSettings = await page.evaluate(() => window.pickmilp.settings());
  check(linkedSettings.model === 'baseline' && linkedSettings.solver === 'microlp' && linkedSettings.fast === false && linkedSettings.timeLimitSecs === 20,
    `a link's settings are the Plan panel's (${JSON.stringify(linkedSettings)})`);
  const linkedRun = await page.evaluate(async () => JSON.parse(await window.pickmilp.solve(window.pickmilp.settings())));
  check(linkedRun.model === 'baseline' && linkedRun.solver === 'microlp' && linkedRun.verified === true,
    `solve(settings()) solves as the panel would (model ${linkedRun.model}, solver ${linkedRun.solver})`);
  await page.goto(`${url}#${fragment}&model=hardest`);
  await page.waitForFunction(() => window.pickmilp !== undefined, null, { timeout: 180_000 });
  await page.waitForTimeout(300);
  check((JSON.parse(await page.evaluate(() => window.pickmilp.scene()))).name === shared.name, 'a link with a bad setting still opens its scene');
  check((await page.evaluate(() => window.pickmilp.settings().model)) === 'baseline', 'and takes none of its settings (the model stays the one before)');
  await page.goto(`${url}#scene=not-a-scene`);
  await page.waitForFunction(() => window.pickmilp !== undefined, null, { timeout: 180_000 });
  await page.waitForTimeout(300);
  const kept2 = JSON.parse(await page.evaluate(() => window.pickmilp.scene()));
  check(kept2.name === shared.name, 'a broken link keeps the current scene');
  await page.screenshot({ path: join(out, 'broken-link.png') });

  // examples/embed.html: a course page with its own scene and buttons drives the app in an
  // iframe through window.pickmilp, as a teacher's page would.
  await page.goto(`${url}examples/embed.html`);
  await page.waitForFunction(() => document.getElementById('result').textContent.includes('is ready'), null, { timeout: 180_000 });
  const ownBefore = await page.evaluate(() => localStorage.getItem('app'));
  await page.click('#load');
  await page.waitForFunction(() => {
    const app = document.getElementById('app').contentWindow.pickmilp;
    return JSON.parse(app.scene()).name === 'course: one box over a wall';
  }, null, { timeout: 10_000 });
  await page.click('#solve');
  await page.waitForFunction(() => !document.getElementById('result').textContent.startsWith('Solving'), null, { timeout: 120_000 });
  const embedded = await page.evaluate(() => document.getElementById('result').textContent);
  check(embedded.startsWith('Plan optimal, verified'), `the embed example loads its scene and solves it (${embedded})`);
  await page.screenshot({ path: join(out, 'embed.png') });
  // The embedded app keeps a session of its own: the course's scene never overwrites the
  // user's saved work (the app saves every second).
  await page.waitForTimeout(2500);
  const stored = await page.evaluate(() => ({ own: localStorage.getItem('app'), embedded: localStorage.getItem('app:embedded') }));
  check(stored.embedded !== null && stored.embedded.includes('course: one box over a wall'), 'the embedded app saves under a key of its own');
  check(stored.own === ownBefore, "the course page leaves the user's saved session alone");
  await page.goto(url);
  await page.waitForFunction(() => window.pickmilp !== undefined, null, { timeout: 180_000 });
  await page.waitForTimeout(300);
  const back = JSON.parse(await page.evaluate(() => window.pickmilp.scene()));
  check(back.name !== 'course: one box over a wall', `the app opens the user's own scene after the course page (${back.name})`);

  // examples/lesson.html: the three models on one scene, step by step, as a class clicks
  // through it.
  await page.goto(`${url}examples/lesson.html`);
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('is ready'), null, { timeout: 180_000 });
  const lessonText = (id) => page.evaluate((i) => document.getElementById(i).textContent, id);
  const lessonStep = async (button, id, done) => {
    await page.click(`#${button}`);
    await page.waitForFunction(([i, d]) => document.getElementById(i).textContent.includes(d)
      || document.getElementById('status').textContent.includes('failed'), [id, done], { timeout: 240_000 });
    return lessonText(id);
  };
  const lessonLoaded = await lessonStep('load', 'status', 'Scene loaded');
  check(lessonLoaded.includes('Scene loaded'), `the lesson loads its scene (${lessonLoaded})`);
  const lessonCompared = await lessonStep('compare', 'compared', 'relaxation');
  check(['Baseline', 'Hard', 'Hard+Soft', 'root gap', 'relaxation'].every((w) => lessonCompared.includes(w)),
    `the lesson's comparison shows each model's size, time, optimum, LP bound and root gap (${lessonCompared.slice(0, 400)})`);
  const lessonRelaxed = await lessonStep('relax', 'relaxed', 'LP bound');
  check(lessonRelaxed.includes('LP bound') && lessonRelaxed.includes('drawn in the view'), `the lesson draws the Baseline's LP relaxation (${lessonRelaxed.slice(0, 300)})`);
  await page.screenshot({ path: join(out, 'lesson-relaxation.png') });
  const lessonRefused = await lessonStep('printed', 'rejected', 'REFUSED');
  check(lessonRefused.includes('REFUSED') && lessonRefused.includes('collide'), `the lesson shows the printed Hard model's refused plan and why (${lessonRefused.slice(0, 200)})`);
  const lessonInspecting = await page.evaluate(() => document.getElementById('app').contentWindow.pickmilp.rejection());
  check(lessonInspecting && lessonInspecting.violations.length > 0, 'the app in the lesson holds the rejected plan');
  await page.screenshot({ path: join(out, 'lesson-rejected.png') });
  const lessonPlanned = await lessonStep('fixed', 'planned', 'verified');
  check(lessonPlanned.includes('optimal, verified'), `the lesson's last step plans with the project's Hard model (${lessonPlanned})`);
  await page.screenshot({ path: join(out, 'lesson.png') });

  // After an internal error the app's state is whatever it was at the panic: every call must
  // throw (or reject) saying so, never answer from it, and a waiting solve() must reject. The
  // debug build (this test's) has window.pickmilpTestPanic() to panic inside the app; it runs
  // in a page of its own, whose console errors are expected.
  const doomed = await context.newPage();
  await openApp(doomed, url);
  const afterPanic = await doomed.evaluate(async (long) => {
    const api = window.pickmilp;
    if (typeof window.pickmilpTestPanic !== 'function') return { error: 'no pickmilpTestPanic in this build' };
    // Three deliveries as built: microlp runs to its limit, so the solve is still waiting.
    api.loadScene(long);
    const waiting = api.solve({ solver: 'microlp', timeLimitSecs: 120, fast: false }).then(() => 'resolved', (e) => e.message);
    await new Promise((r) => setTimeout(r, 500));
    let panicked = false;
    try { window.pickmilpTestPanic(); } catch { panicked = true; }
    const thrown = {};
    const calls = {
      scene: () => api.scene(), sceneObject: () => api.sceneObject(), plan: () => api.plan(), planObject: () => api.planObject(),
      frameCount: () => api.frameCount(), rejection: () => api.rejection(), inspectRejected: () => api.inspectRejected(true),
      cancel: () => api.cancel(), loadScene: () => api.loadScene(api.scene), on: () => api.on('plan', () => {}),
      off: () => api.off('plan', () => {}),
    };
    for (const [name, call] of Object.entries(calls)) {
      try { call(); thrown[name] = null; } catch (e) { thrown[name] = e.message; }
    }
    // A promise that never settles is a failure too, not a hang.
    const settled = (p) => Promise.race([p, new Promise((r) => setTimeout(() => r('still pending'), 5000))]);
    for (const name of ['solve', 'compare']) {
      try {
        thrown[name] = await settled(api[name]().then(() => null, (e) => e.message));
      } catch (e) { thrown[name] = e.message; }
    }
    const pending = await settled(waiting);
    const shown = getComputedStyle(document.getElementById('pickmilp_error')).display !== 'none';
    return { panicked, thrown, pending, shown };
  }, three);
  const said = (m) => typeof m === 'string' && m.startsWith('the app stopped after an internal error:') && m.includes('pickmilpTestPanic');
  const quiet = Object.entries(afterPanic.thrown || {}).filter(([, m]) => !said(m)).map(([name, m]) => `${name}: ${m}`);
  check(afterPanic.error === undefined && afterPanic.panicked && quiet.length === 0 && afterPanic.shown,
    `after an internal error every call throws or rejects saying so (${afterPanic.error || quiet.join('; ') || Object.keys(afterPanic.thrown).join(', ')})`);
  check(said(afterPanic.pending), `after an internal error a waiting solve() rejects (${afterPanic.pending})`);
  await doomed.close();
} catch (e) {
  check(false, `the test ran to its end: ${e.message}`);
  await page.screenshot({ path: join(out, 'failure.png') }).catch(() => {});
} finally {
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ': ' + consoleErrors.slice(0, 5).join(' | ') : ''}`);
  await writeFile(join(out, 'console-errors.txt'), consoleErrors.join('\n'));
  await context.close();
  server.close();
}
console.log(`screenshots in ${out}`);
process.exit(failures.length === 0 ? 0 : 1);
