// The search console end to end: starts `castaway serve` on a scenario, drives the page in
// headless Chromium and checks what a coordinator would look at: both aircraft and the
// probability map drawn, a sighting that raises the probability where it is placed, an area
// searched that lowers it, an aircraft's .plan downloaded, and a look back over the search.
//
//   CASTAWAY=build/apps/castaway/castaway SCENARIO=examples/raft-arome-leeway-team.yaml \
//     node console/tests/browser.mjs
//
// Environment: CASTAWAY (required: the castaway binary), SCENARIO (default: the two-aircraft
// example beside this repository), CHROMIUM (default /usr/bin/chromium), ARTEFACTS (the folder for
// the screenshots walkthrough-NN-*.png; default a new temporary folder), SERVE_ARGS (extra
// arguments for `castaway serve`, split on spaces), TIMEOUT_S (the whole test's limit, default 240).
// Exit status 0 when every check passed, 1 when one failed, 2 when the test could not run.
import { mkdtempSync, mkdirSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

const { startServer: serve, stopServer } = await import(new URL('../../tools/console-serve.mjs', import.meta.url));

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..');
const CASTAWAY = process.env.CASTAWAY;
const SCENARIO = path.resolve(process.env.SCENARIO ?? path.join(repo, 'examples', 'raft-arome-leeway-team.yaml'));
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const ARTEFACTS = process.env.ARTEFACTS ?? mkdtempSync(path.join(os.tmpdir(), 'castaway-console-artefacts-'));
const TIMEOUT_S = Number(process.env.TIMEOUT_S ?? 240);
const EXTRA = (process.env.SERVE_ARGS ?? '').split(/\s+/).filter(Boolean);

if (!CASTAWAY) {
  console.error('browser.mjs: set CASTAWAY to the castaway binary');
  process.exit(2);
}
mkdirSync(ARTEFACTS, { recursive: true });
// The screenshots of an earlier run go (only those this test writes), so that the folder holds one walk-through.
for (const f of readdirSync(ARTEFACTS)) if (/^walkthrough-\d\d-[a-z-]+\.png$/.test(f)) rmSync(path.join(ARTEFACTS, f));

let server;
let browser;
let page;
let outDir;
let failed = false;
let shots = 0;

const watchdog = setTimeout(() => {
  console.error(`browser.mjs: over ${TIMEOUT_S} s: stopping`);
  failed = true;
  cleanup().finally(() => process.exit(1));
}, TIMEOUT_S * 1000);

/** Starts `castaway serve` and resolves to its base URL, read off its "listening on" line. */
async function startServer() {
  outDir = mkdtempSync(path.join(os.tmpdir(), 'castaway-console-out-'));
  server = await serve({
    castaway: CASTAWAY, scenario: SCENARIO, out: outDir, args: ['--speed', '20', ...EXTRA], echo: true,
    onStderr: (chunk) => process.stderr.write(`[server] ${chunk}`),
  });
  return server.base;
}

async function cleanup() {
  clearTimeout(watchdog);
  try {
    await browser?.close();
  } catch { /* already gone */ }
  if (server) await stopServer(server, { signal: 'SIGTERM', killAfterMs: 5000 });
  if (outDir) rmSync(outDir, { recursive: true, force: true });
}

async function check(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    console.log(`ok   ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  } catch (err) {
    console.log(`FAIL ${name}: ${err.message}`);
    throw err;
  }
}

async function shot(page, name) {
  shots += 1;
  const file = path.join(ARTEFACTS, `walkthrough-${String(shots).padStart(2, '0')}-${name}.png`);
  await page.screenshot({ path: file });
}

/** The probability of the cell holding (x, y) in a belief answer, p = value / 65535 * max. */
function probabilityAt(belief, x, y) {
  const g = belief.grid;
  const i = Math.floor((x - g.x_min) / g.cell_size);
  const j = Math.floor((y - g.y_min) / g.cell_size);
  const bytes = Buffer.from(belief.cells, 'base64');
  return (bytes.readUInt16LE(2 * (j * g.nx + i)) / 65535) * belief.max;
}

/** The probability mass of the belief in a rectangle of cells centred on (x, y). */
function massNear(belief, x, y, half) {
  const g = belief.grid;
  const bytes = Buffer.from(belief.cells, 'base64');
  let sum = 0;
  for (let j = Math.floor((y - half - g.y_min) / g.cell_size); j <= Math.floor((y + half - g.y_min) / g.cell_size); j += 1) {
    for (let i = Math.floor((x - half - g.x_min) / g.cell_size); i <= Math.floor((x + half - g.x_min) / g.cell_size); i += 1) {
      if (i >= 0 && j >= 0 && i < g.nx && j < g.ny) sum += (bytes.readUInt16LE(2 * (j * g.nx + i)) / 65535) * belief.max;
    }
  }
  return sum;
}

async function main() {
  const base = await startServer();
  const get = async (p) => {
    const res = await fetch(base + p);
    assert.ok(res.ok, `GET ${p}: ${res.status}`);
    return res.json();
  };
  const scenario = await get('/api/scenario');
  const { grid } = scenario;
  // A place well away from the datum and inside the grid for the sighting and the area searched:
  // chosen on the belief's grid at the sighting, as a grid may follow the drift.
  const spot = {};
  const chooseSpot = (g) => {
    spot.x = g.x_min + g.nx * g.cell_size * 0.3;
    spot.y = g.y_min + g.ny * g.cell_size * 0.7;
  };
  chooseSpot(grid);

  browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
  const context = await browser.newContext({ viewport: { width: 1366, height: 768 }, acceptDownloads: true });
  page = await context.newPage();
  const problems = [];
  let expected400 = 0;
  page.on('console', (msg) => {
    if (msg.type() !== 'error' && msg.type() !== 'warning') return;
    const text = msg.text();
    // The one refusal this test provokes on purpose shows in the console as a failed load.
    if (expected400 > 0 && /status of 400/.test(text)) {
      expected400 -= 1;
      return;
    }
    problems.push(`console ${msg.type()}: ${text}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));

  const body = page.locator('body');
  const bodyNumber = (attr) => body.getAttribute(attr).then(Number);
  const waitBody = (predicate, arg, timeout = 20000) => page.waitForFunction(predicate, arg, { timeout });
  const mapPoint = async (x, y) => {
    const box = await page.locator('#map').boundingBox();
    const p = await page.evaluate(([a, b]) => window.castawayConsole.containerPoint(a, b), [x, y]);
    return { x: box.x + p.x, y: box.y + p.y };
  };
  /** Sends the shown form and resolves to the server's answer (202's apply_at_step). */
  const submit = async (kind) => {
    const answer = page.waitForResponse((r) => r.url().endsWith('/api/inputs') && r.request().method() === 'POST');
    await page.click(`#${kind}-submit`);
    const res = await answer;
    return { status: res.status(), body: await res.json() };
  };
  /**
   * Waits until input `id` is applied and the page shows the belief that followed it; resolves
   * to that belief as /api/belief gives it. (The clock is paused meanwhile, so that the map holds
   * still: an input due now is applied at once.)
   */
  const appliedBelief = async (id) => {
    await page.locator(`#input-log li[data-id="${id}"][data-status="applied"]`).waitFor({ timeout: 20000 });
    const belief = await get('/api/belief');
    await waitBody((max) => document.body.dataset.view === 'live' && document.body.dataset.beliefMax === max,
      String(belief.max));
    return belief;
  };

  await check('the page loads and draws a belief', async () => {
    await page.goto(`${base}/`);
    await waitBody(() => Number(document.body.dataset.beliefsRendered) >= 1 && Number(document.body.dataset.step) >= 1);
  });

  await check('both aircraft have a marker', async () => {
    assert.ok(scenario.searchers.length >= 1, 'the scenario names no searcher');
    for (const name of scenario.searchers) {
      await page.locator(`[data-testid="aircraft-${name}"]`).waitFor({ state: 'visible', timeout: 10000 });
    }
  });

  await check('the probability map is an image overlay of the grid', async () => {
    const overlay = page.locator('img[data-testid="belief-overlay"]');
    const box = await overlay.boundingBox();
    assert.ok(box && box.width > 50 && box.height > 50, `overlay box ${JSON.stringify(box)}`);
    const size = await overlay.evaluate((img) => [img.naturalWidth, img.naturalHeight]);
    assert.deepEqual(size, [grid.nx, grid.ny]);
    // The P_k chart has points, and every visible input has a label.
    await waitBody(() => Number(document.getElementById('pk-chart').dataset.points) > 1);
    const unlabelled = await page.evaluate(() => [...document.querySelectorAll('input, select, textarea')]
      .filter((el) => el.type !== 'hidden' && !el.labels?.length && !el.getAttribute('aria-label') && !el.closest('.leaflet-control'))
      .map((el) => el.id || el.outerHTML.slice(0, 60)));
    assert.deepEqual(unlabelled, [], 'inputs without a label');
  });
  await page.mouse.move(...Object.values(await mapPoint(0, 0)));
  await shot(page, 'overview');

  await check('a refused input shows the server\'s error beside its form', async () => {
    await page.selectOption('#input-kind', 'sighting');
    await page.selectOption('#sighting-type', 'gaussian');
    await page.fill('#sighting-x', String(Math.round(spot.x)));
    await page.fill('#sighting-y', String(Math.round(spot.y)));
    await page.fill('#sighting-weight', '1.5');
    expected400 += 1;
    const res = await submit('sighting');
    assert.equal(res.status, 400, `weight 1.5 answered ${res.status}`);
    const text = await page.locator('#sighting-error').textContent();
    assert.ok(text.includes(res.body.error), `error shown "${text}", server said "${res.body.error}"`);
  });
  await shot(page, 'refused-input');

  await check('the clock pauses from the page', async () => {
    await page.click('#pause-button');
    await waitBody(() => document.body.dataset.paused === 'true');
  });

  let afterSighting;
  await check('a sighting placed by clicking the map raises the probability there', async () => {
    const before = await get('/api/belief');
    chooseSpot(before.grid);
    const pBefore = probabilityAt(before, spot.x, spot.y);
    const rendered = await bodyNumber('data-beliefs-rendered');
    await page.click('#sighting-pick');
    await page.locator('#pick-banner').waitFor({ state: 'visible' });
    const at = await mapPoint(spot.x, spot.y);
    await page.mouse.click(at.x, at.y);
    const x = Number(await page.inputValue('#sighting-x'));
    const y = Number(await page.inputValue('#sighting-y'));
    assert.ok(Math.abs(x - spot.x) < 2 * grid.cell_size && Math.abs(y - spot.y) < 2 * grid.cell_size,
      `picked (${x}, ${y}) for (${spot.x}, ${spot.y})`);
    await page.fill('#sighting-sigma', '800');
    await page.fill('#sighting-weight', '0.5');
    const res = await submit('sighting');
    assert.equal(res.status, 202, JSON.stringify(res.body));
    await page.locator('#sighting-status').filter({ hasText: 'Accepted' }).waitFor();
    afterSighting = await appliedBelief(res.body.id);
    assert.ok(await bodyNumber('data-beliefs-rendered') > rendered, 'no new belief rendered');
    const pAfter = probabilityAt(afterSighting, x, y);
    // (1 − w) · belief + w · prior: the prior's peak cell holds c² / (2π σ²); 80 % of what the
    // sighting adds there is asked for (a sighting near the grid's edge loses some off it).
    const c = afterSighting.grid.cell_size;
    const expected = 0.5 * pBefore + 0.4 * (c * c) / (2 * Math.PI * 800 * 800);
    assert.ok(pAfter > expected, `p at the sighting ${pBefore} -> ${pAfter} (expected > ${expected})`);
    // The page says the same under the pointer.
    await page.mouse.move(at.x, at.y);
    const shown = Number(await page.locator('#readout').getAttribute('data-p'));
    assert.ok(shown > expected, `hover readout p ${shown} (before: ${pBefore}, expected > ${expected})`);
    await page.locator('.leaflet-interactive.input-sighting').first().waitFor({ state: 'attached' });
  });
  await shot(page, 'sighting');

  await check('an area searched (a rectangle drawn on the map) lowers the probability in it', async () => {
    const half = 600;
    const mBefore = massNear(await get('/api/belief'), spot.x, spot.y, half / 2);
    await page.selectOption('#input-kind', 'area_searched');
    await page.selectOption('#area_searched-type', 'rectangle');
    await page.click('#area_searched-pick');
    const a = await mapPoint(spot.x - half, spot.y - half);
    const b = await mapPoint(spot.x + half, spot.y + half);
    await page.mouse.click(a.x, a.y);
    await page.mouse.move(b.x, b.y);
    await page.mouse.click(b.x, b.y);
    assert.ok(Number(await page.inputValue('#area_searched-xmax')) > Number(await page.inputValue('#area_searched-xmin')));
    await page.fill('#area_searched-pod', '0.9');
    await page.fill('#area_searched-unit', 'lifeboat');
    const res = await submit('area_searched');
    assert.equal(res.status, 202, JSON.stringify(res.body));
    const mAfter = massNear(await appliedBelief(res.body.id), spot.x, spot.y, half / 2);
    assert.ok(mAfter < 0.5 * mBefore, `mass in the area searched ${mBefore} -> ${mAfter}`);
    const at = await mapPoint(spot.x, spot.y);
    await page.mouse.move(at.x, at.y);
    const shown = Number(await page.locator('#readout').getAttribute('data-p'));
    assert.ok(shown < 0.5 * probabilityAt(afterSighting, spot.x, spot.y), `hover readout p ${shown}`);
  });
  await shot(page, 'area-searched');

  await check('a replan asked for from the page is applied', async () => {
    await page.selectOption('#input-kind', 'replan');
    const res = await submit('replan');
    assert.equal(res.status, 202, JSON.stringify(res.body));
    await page.locator(`#input-log li[data-id="${res.body.id}"][data-status="applied"]`).waitFor({ timeout: 20000 });
  });
  await shot(page, 'replan');

  await check('the clock resumes', async () => {
    await page.click('#pause-button');
    await waitBody(() => document.body.dataset.paused === 'false');
    const s0 = await bodyNumber('data-step');
    await waitBody((s) => Number(document.body.dataset.step) > s + 20, s0);
  });

  await check('an aircraft\'s .plan downloads from the page as a QGroundControl plan', async () => {
    if (!scenario.origin) {
      // Routes are written on the Earth: without geography the page offers none.
      await page.locator('[data-testid="downloads-none"]').waitFor();
      console.log('     (no geography: no downloads offered, none tried)');
      return;
    }
    const name = scenario.searchers[0];
    const download = page.waitForEvent('download');
    await page.click(`[data-testid="download-plan-${name}"]`);
    const file = await (await download).path();
    const plan = JSON.parse(readFileSync(file, 'utf8'));
    assert.equal(plan.fileType, 'Plan');
    assert.ok(Array.isArray(plan.mission?.items) && plan.mission.items.length > 0, 'mission.items is empty');
    // The waypoint list of the other aircraft: QGC WPL 110, home and one waypoint a line.
    const other = scenario.searchers[scenario.searchers.length - 1];
    const wpl = page.waitForEvent('download');
    await page.click(`[data-testid="download-waypoints-${other}"]`);
    const lines = readFileSync(await (await wpl).path(), 'utf8').trim().split('\n');
    assert.equal(lines[0], 'QGC WPL 110');
    assert.ok(lines.length >= 3 && lines.slice(1).every((l) => l.split('\t').length === 12), 'waypoint lines');
    await page.locator('#downloads').scrollIntoViewIfNeeded().catch(() => {});
    await shot(page, 'routes-downloaded');
  });

  await check('the time slider looks back at an earlier step, and Live returns', async () => {
    const now = await bodyNumber('data-step');
    const k = Math.max(1, Math.floor(now / 3));
    const rendered = await bodyNumber('data-beliefs-rendered');
    await page.evaluate((v) => {
      const slider = document.getElementById('time-slider');
      slider.value = String(v);
      slider.dispatchEvent(new Event('input', { bubbles: true }));
    }, k);
    await waitBody(([kk, r]) => document.body.dataset.view === 'past'
      && Number(document.body.dataset.beliefsRendered) > r
      && Number(document.body.dataset.beliefStep) <= kk, [k, rendered]);
    const label = await page.locator('#time-label').textContent();
    assert.ok(label.includes(`step ${k}`), `time label "${label}"`);
    const shownStep = await bodyNumber('data-belief-step');
    assert.ok(shownStep < now, `map of step ${shownStep}, now ${now}`);
    await shot(page, 'look-back');
    // Keyboard: the slider moves with the arrow keys too.
    await page.focus('#time-slider');
    await page.keyboard.press('ArrowLeft');
    await waitBody((kk) => Number(document.body.dataset.viewStep) === kk - 1, k);
    await page.click('#live-button');
    await waitBody(() => document.body.dataset.view === 'live');
  });

  await check('pause and step the clock', async () => {
    await page.click('#pause-button');
    await waitBody(() => document.body.dataset.paused === 'true');
    const s0 = await bodyNumber('data-step');
    await page.fill('#step-count', '5');
    await page.click('#step-button');
    await waitBody((s) => Number(document.body.dataset.step) >= s + 5, s0);
    await shot(page, 'paused');
    await page.click('#pause-button');
    await waitBody(() => document.body.dataset.paused === 'false');
  });

  await check('every other input is sent from its form and applied', async () => {
    await page.click('#pause-button');
    await waitBody(() => document.body.dataset.paused === 'true');
    const g = (await get('/api/belief')).grid;
    const at = (fx, fy) => [g.x_min + g.nx * g.cell_size * fx, g.y_min + g.ny * g.cell_size * fy].map(Math.round);
    const send = async (kind, fill) => {
      await page.selectOption('#input-kind', kind);
      await fill();
      const res = await submit(kind);
      assert.equal(res.status, 202, `${kind}: ${JSON.stringify(res.body)}`);
      await page.locator(`#input-log li[data-id="${res.body.id}"][data-status="applied"]`).waitFor({ timeout: 20000 });
    };
    const gaussian = async (kind, [x, y], sigma) => {
      await page.selectOption(`#${kind}-type`, 'gaussian');
      await page.fill(`#${kind}-x`, String(x));
      await page.fill(`#${kind}-y`, String(y));
      await page.fill(`#${kind}-sigma`, String(sigma));
    };
    const [cx, cy] = at(0.55, 0.45);
    await send('detection', () => gaussian('detection', [cx, cy], 400));
    // A reported detection puts most of the belief within a few σ of the contact.
    assert.ok(massNear(await get('/api/belief'), cx, cy, 1200) > 0.8, 'the belief did not gather at the contact');
    await send('false_alarm', async () => {
      await gaussian('false_alarm', [cx, cy], 300);
      await page.fill('#false_alarm-pod', '0.9');
    });
    const [dx, dy] = at(0.5, 0.5);
    await send('datum', () => gaussian('datum', [dx, dy], 1500));
    const [vx, vy] = at(0.2, 0.2);
    await send('add_vehicle', async () => {
      await page.fill('#add_vehicle-name', 'radar-3');
      await page.fill('#add_vehicle-x', String(vx));
      await page.fill('#add_vehicle-y', String(vy));
    });
    await page.locator('[data-testid="aircraft-radar-3"]').waitFor({ state: 'visible', timeout: 10000 });
    await page.locator('#send_home-name option[value="radar-3"]').waitFor({ state: 'attached', timeout: 10000 });
    await send('send_home', () => page.selectOption('#send_home-name', 'radar-3'));
    const last = scenario.searchers[scenario.searchers.length - 1];
    await send('remove_vehicle', () => page.selectOption('#remove_vehicle-name', last));
    const state = await get('/api/state');
    const status = Object.fromEntries(state.searchers.map((s) => [s.name, s.status]));
    assert.equal(status['radar-3'], 'home');
    assert.equal(status[last], 'removed');
  });
  await shot(page, 'every-input');

  await check('no console errors or warnings', async () => {
    assert.deepEqual(problems, []);
  });
}

try {
  await main();
} catch (err) {
  failed = true;
  if (!(err instanceof assert.AssertionError)) console.error(err.stack ?? err);
  if (page) await shot(page, 'failure').catch(() => {});
}
await cleanup();
console.log(`screenshots: ${ARTEFACTS}`);
console.log(failed ? 'browser test: FAILED' : 'browser test: passed');
process.exit(failed ? 1 : 0);
