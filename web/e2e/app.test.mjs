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
// never handed out, and compare()'s numbers equal the CLI's (PICKMILP_CLI, by default
// target/debug/pickmilp). Screenshots go to OUT for a human to look at.
//
// usage: node web/e2e/app.test.mjs DIST OUT [SCENE...]

import { readFile, mkdir, writeFile } from 'node:fs/promises';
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
const server = await serve(dist);
const url = server.url;

const failures = [];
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
  const oneDelivery = await readFile(join(root, 'assets/scenes/one-delivery.json'), 'utf8');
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
  const three = await readFile(join(root, 'assets/scenes/three-deliveries.json'), 'utf8');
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
    const plan = JSON.parse(await window.pickmilp.solve({ solver: 'microlp', timeLimitSecs: 3, fast: false }));
    done = true;
    return { status: plan.status, ticks, frames: window.pickmilp.frameCount() - framesBefore };
  });
  if (fullSize) await page.setViewportSize(fullSize);
  check(live.status !== 'optimal', `the long solve ran to its limit (status ${live.status})`);
  // microlp reports between its slices of branch and bound; the listener hears them, the last
  // one too when it comes with the solve's end.
  const progressHeard = await page.evaluate(() => window.heard.progress);
  check(progressHeard >= 1, `progress listeners hear the reports of a running solve (${progressHeard} reports)`);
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
  const swap = await readFile(join(root, 'assets/scenes/swap.json'), 'utf8');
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
  const lift = await readFile(join(root, 'assets/scenes/lift-through.json'), 'utf8');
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
  const liftFile = join(root, 'assets/scenes/lift-through.json');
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
      && plan.verified === row.verified && Math.abs(plan.j_time - row.jTime) < 1e-6;
    if (!same) mismatches.push(`${row.label}: app ${row.binaries}/${row.rows}/${row.jTime}, CLI ${plan.stats.binaries}/${plan.stats.constraints}/${plan.j_time}`);
  }
  check((rows || []).length === 5 && mismatches.length === 0, `the comparison's numbers are the CLI's (${mismatches.join('; ') || 'binaries, rows, verdict and J_time of every model'})`);
  await page.screenshot({ path: join(out, 'compare.png') });

  // HiGHS in WebAssembly, the browser's default solver, on the default two-delivery scene.
  const wall = await readFile(join(root, 'assets/scenes/two-deliveries-wall.json'), 'utf8');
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
  await page.waitForTimeout(1500);
  await page.screenshot({ path: join(out, 'solved-highs-wasm.png') });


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
  let lastTaken = JSON.parse(wall).name;
  for (const file of corpus) {
    const text = await readFile(file, 'utf8').catch(() => '');
    const taken = await page.evaluate((t) => { try { window.pickmilp.loadScene(t); return true; } catch { return false; } }, text);
    if (taken) {
      lastTaken = JSON.parse(text).name;
      if (!(await appTakes(lastTaken))) break;
    }
    const alive = await page.evaluate(() => { try { JSON.parse(window.pickmilp.scene()); return true; } catch { return false; } });
    if (!alive) break;
    survived += 1;
  }
  check(survived === corpus.length, `the page took ${corpus.length} corpus files through loadScene and still answers`);

  const before = await page.evaluate(() => window.pickmilp.frameCount());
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
