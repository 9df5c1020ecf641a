// Solve times in the browser, measured through window.pickmilp in Debian's Chromium (not
// estimated from native runs): one solve at a time, in the app's Web Worker, with the app's
// default mode (fast exact, Hard model) unless told otherwise.
//
// usage: node web/bench/browser-bench.mjs DIST OUT.csv SOLVERS TIME_LIMIT_SECS SCENE.json...
//   SOLVERS: comma-separated, e.g. highs-wasm,microlp
// Each scene is solved, then edited (a delivery and an obstacle moved by a few cm) and solved
// again. Prints a summary (medians) and writes one CSV row per solve. The page runs at a small
// viewport (software WebGL's fill rate is not what is measured), and during every solve the
// longest gap between two animation frames is recorded: what the solve adds to the page's main
// thread (its start, progress, first plan and end) shows there.

import { readFile, writeFile } from 'node:fs/promises';
import { basename } from 'node:path';
import { cpus } from 'node:os';
import { serve, launch, openApp } from '../e2e/browser.mjs';

const [dist, out, solverList, limitText, ...scenes] = process.argv.slice(2);
if (!dist || !out || !solverList || !limitText || scenes.length === 0) {
  console.error('usage: node web/bench/browser-bench.mjs DIST OUT.csv SOLVERS TIME_LIMIT_SECS SCENE.json...');
  process.exit(2);
}
const solvers = solverList.split(',');
const timeLimitSecs = Number(limitText);
const server = await serve(dist);
const { context, page } = await launch();
await openApp(page, server.url);
await page.setViewportSize({ width: 320, height: 240 });
// The page's own longest frame gap while idle, over 3 s: what a solve's gaps compare with.
const idleGapMs = await page.evaluate(() => new Promise((resolve) => {
  let gap = 0;
  let last = performance.now();
  const end = last + 3000;
  const tick = (now) => { gap = Math.max(gap, now - last); last = now; if (now < end) requestAnimationFrame(tick); else resolve(gap); };
  requestAnimationFrame(tick);
}));

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length === 0 ? NaN : s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const rows = ['instance,solver,status,verified,wall_seconds,solver_seconds,first_plan_seconds,nodes,lp_iterations,j_time,completion_step,max_frame_gap_ms'];
const results = {};
// An edit as a user makes one: the first delivery dragged 3 cm along y, the first obstacle 2 cm
// along x. The solve after it is reported as "SOLVER after an edit" (instance NAME+edit).
const edited = (json) => {
  const s = JSON.parse(json);
  if (s.deliveries?.[0]) s.deliveries[0].start[1] += 0.03;
  if (s.obstacles?.[0]) s.obstacles[0].center[0] += 0.02;
  return JSON.stringify(s);
};
for (const file of scenes) {
  const original = await readFile(file, 'utf8');
  for (const [json, suffix] of [[original, ''], [edited(original), '+edit']])
  for (const solverName of solvers) {
    const solver = solverName;
    const key = suffix ? `${solverName} after an edit` : solverName;
    const loaded = await page.evaluate((t) => { try { window.pickmilp.loadScene(t); return true; } catch { return false; } }, json);
    if (!loaded) { console.log(`${basename(file, '.json')}${suffix}: the edited scene is invalid, skipped`); continue; }
    const r = await page.evaluate(async ({ solver, timeLimitSecs }) => {
      let gap = 0;
      let last = performance.now();
      let done = false;
      const tick = (now) => { gap = Math.max(gap, now - last); last = now; if (!done) requestAnimationFrame(tick); };
      requestAnimationFrame(tick);
      const started = performance.now();
      try {
        const plan = JSON.parse(await window.pickmilp.solve({ solver, timeLimitSecs }));
        return { plan, wall: (performance.now() - started) / 1000, gap };
      } catch (e) {
        return { error: String(e.message), wall: (performance.now() - started) / 1000, gap };
      } finally {
        done = true;
      }
    }, { solver, timeLimitSecs });
    const p = r.plan;
    const name = basename(file, '.json') + suffix;
    rows.push([name, solver, p?.status ?? 'error', p?.verified ?? false, r.wall.toFixed(3), p?.stats.seconds?.toFixed(3) ?? '',
      p?.stats.first_plan_seconds?.toFixed(3) ?? '', p?.stats.nodes ?? '', p?.stats.lp_iterations ?? '', p?.j_time ?? '', p?.completion_step ?? '', r.gap.toFixed(1)].join(','));
    (results[key] ??= []).push(r);
    console.log(`${name} ${solver}: ${p?.status ?? r.error} verified=${p?.verified} wall ${r.wall.toFixed(2)} s first plan ${p?.stats.first_plan_seconds?.toFixed(2)} s`);
  }
}
await writeFile(out, rows.join('\n') + '\n');
const browser = context.browser()?.version() ?? 'chromium';
console.log(`\nChromium ${browser}, ${cpus().length} logical cores (${cpus()[0]?.model}), time limit ${timeLimitSecs} s, ${scenes.length} scenes`);
console.log(`the idle page's longest frame gap over 3 s, before any solve: ${idleGapMs.toFixed(0)} ms`);
console.log('| solver | optimal | verified plans | wall median s | first plan median s | longest frame gap, median (max) ms |');
console.log('|---|---|---|---|---|---|');
for (const solver of Object.keys(results)) {
  const rs = results[solver];
  const optimal = rs.filter((r) => r.plan?.status === 'optimal' && r.plan.verified);
  const verified = rs.filter((r) => r.plan?.verified);
  const firsts = rs.map((r) => r.plan?.stats.first_plan_seconds).filter((x) => typeof x === 'number');
  const gaps = rs.map((r) => r.gap);
  console.log(`| ${solver} | ${optimal.length}/${rs.length} | ${verified.length}/${rs.length} | ${median(optimal.map((r) => r.wall)).toFixed(2)} | ${median(firsts).toFixed(2)} | ${median(gaps).toFixed(0)} (${Math.max(...gaps).toFixed(0)}) |`);
}
await context.close();
server.close();
