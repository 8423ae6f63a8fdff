#!/usr/bin/env node
// End-to-end test of castaway serve's HTTP interface (docs/console-api.md), with Node's own
// modules only: (a) bad requests are refused with a clear error and change nothing, and a flood of
// inputs is throttled without losing one that was accepted; (b) a server killed with SIGKILL and
// started again with --resume comes back to the same step and the same belief; (c) two watching
// pages see the inputs in the same order.
//
//   CASTAWAY=build/castaway node tools/console-http-test.mjs
// Environment: CASTAWAY (the binary; default build/castaway beside this folder), SCENARIO (default
// examples/raft-geo-point.yaml), KEEP=1 keeps the output folders. Exit status 0 when all passed.
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { request as jsonRequest, startServer as serve, stopServer as stop } from './console-serve.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const CASTAWAY = process.env.CASTAWAY || path.join(here, '..', 'build', 'castaway');
const SCENARIO = path.resolve(process.env.SCENARIO || path.join(here, '..', 'examples', 'raft-geo-point.yaml'));
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'castaway-http-test-'));

let failures = 0;
let checks = 0;
function check(ok, what, detail) {
  checks += 1;
  if (ok) {
    console.log(`  ok    ${what}`);
  } else {
    failures += 1;
    console.log(`  FAIL  ${what}${detail === undefined ? '' : `: ${typeof detail === 'string' ? detail : JSON.stringify(detail)}`}`);
  }
  return ok;
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// ---------------------------------------------------------------------------------------------
// The server and HTTP

const startServer = (out, args = []) => serve({ castaway: CASTAWAY, scenario: SCENARIO, out, args });
const stopServer = async (server, signal = 'SIGINT') => (await stop(server, { signal })).status;

const agent = new http.Agent({ keepAlive: true, maxSockets: 16 });
const request = (base, method, route, body) => jsonRequest(base, method, route, body, { agent });
const get = (base, route) => request(base, 'GET', route);
const post = (base, route, body) => request(base, 'POST', route, body);

async function exactBelief(base) {
  const r = await get(base, '/api/belief?encoding=f64');
  if (r.status !== 200) throw new Error(`GET /api/belief?encoding=f64: ${r.status} ${r.text.slice(0, 200)}`);
  const bytes = Buffer.from(r.json.cells, 'base64');
  const cells = new Float64Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length));
  return { step: r.json.step, bytes, cells, outside: r.json.outside, grid: r.json.grid };
}
const state = async (base) => (await get(base, '/api/state')).json;
const history = async (base) => (await get(base, '/api/history')).json;

async function waitFor(what, test, timeoutMs = 30000) {
  const until = Date.now() + timeoutMs;
  for (;;) {
    const value = await test();
    if (value) return value;
    if (Date.now() > until) throw new Error(`timed out waiting for ${what}`);
    await sleep(20);
  }
}
async function fly(base, steps) {
  const before = (await state(base)).step;
  const r = await post(base, '/api/control', { step: steps });
  if (r.status !== 200) throw new Error(`POST /api/control {step: ${steps}}: ${r.status} ${r.text}`);
  return waitFor(`step ${before + steps}`, async () => {
    const s = await state(base);
    return s.step >= before + steps ? s : null;
  });
}
async function allApplied(base, ids) {
  return waitFor(`inputs ${[...ids].join(', ')} applied`, async () => {
    const h = await history(base);
    const byId = new Map(h.inputs.map((i) => [i.id, i]));
    return [...ids].every((id) => byId.get(id) && byId.get(id).status !== 'waiting') ? h : null;
  });
}

//! A watching page: the server-sent events of /api/events, parsed.
function watch(base) {
  const events = [];
  const inputs = [];
  let buffer = '';
  const req = http.get(`${base}/api/events`, { agent: false }, (res) => {
    res.setEncoding('utf8');
    res.on('data', (chunk) => {
      buffer += chunk;
      let end;
      while ((end = buffer.indexOf('\n\n')) >= 0) {
        const block = buffer.slice(0, end);
        buffer = buffer.slice(end + 2);
        let name = 'message';
        const data = [];
        for (const line of block.split('\n')) {
          if (line.startsWith('event:')) name = line.slice(6).trim();
          else if (line.startsWith('data:')) data.push(line.slice(5).replace(/^ /, ''));
        }
        if (data.length === 0) continue;
        events.push(name);
        if (name === 'input') inputs.push(JSON.parse(data.join('\n')));
      }
    });
  });
  req.on('error', () => {});
  return { events, inputs, close: () => req.destroy() };
}

// ---------------------------------------------------------------------------------------------
// (a) Bad requests change nothing; a flood is throttled, and what was taken is kept

async function badRequests() {
  console.log('(a) bad requests are refused with a clear error and leave the search unchanged');
  const server = await startServer(path.join(work, 'bad'), ['--speed', '0', '--quiet']);
  const base = server.base;
  try {
    await fly(base, 5);
    const before = await exactBelief(base);
    const stateBefore = await state(base);
    const historyBefore = await history(base);
    const scenario = (await get(base, '/api/scenario')).json;
    const big = JSON.stringify({ kind: 'replan', note: 'x'.repeat(100 * 1024) });
    const cases = [
      { what: 'malformed JSON', body: '{"kind": "sighting", ', status: 400, error: /not JSON/ },
      { what: 'a JSON array, not an object', body: '[{"kind": "replan"}]', status: 400, error: /object/ },
      { what: 'a JSON string, not an object', body: '"replan"', status: 400, error: /object/ },
      { what: 'an unknown kind', body: { kind: 'teleport' }, status: 400, field: 'kind' },
      { what: 'no kind', body: { weight: 0.3 }, status: 400, field: 'kind' },
      { what: 'an unknown field', body: { kind: 'replan', urgency: 'high' }, status: 400, field: 'urgency' },
      {
        what: 'a sighting with weight 1.5',
        body: { kind: 'sighting', weight: 1.5, prior: { mean: [1000, 500], sigma: 300 } },
        status: 400, field: 'weight',
      },
      {
        what: 'a sighting off the grid (mean [1e6, 0])',
        body: { kind: 'sighting', weight: 0.3, prior: { mean: [1e6, 0], sigma: 300 } },
        status: 400, field: 'prior',
      },
      {
        what: 'latitude 95',
        body: { kind: 'sighting', weight: 0.3, prior: { type: 'datum_point', position: { latitude: 95, longitude: 4 }, error_nm: 1 } },
        status: 400, field: 'prior.position.latitude',
      },
      {
        what: 'an area searched with pod 0',
        body: { kind: 'area_searched', pod: 0, area: { type: 'rectangle', min: [0, 0], max: [2000, 2000] } },
        status: 400, field: 'pod',
      },
      {
        what: 'an aircraft added that starts off the grid',
        body: { kind: 'add_vehicle', vehicle: { name: 'far', speed: 50, max_turn_rate: 1.1607, start: { x: 1e6, y: 0, heading_deg: 0 } } },
        status: 400, field: 'vehicle.start',
      },
      {
        what: `an aircraft added under a name taken (${scenario.searchers[0]})`,
        body: { kind: 'add_vehicle', vehicle: { name: scenario.searchers[0], speed: 50, max_turn_rate: 1.1607, start: { x: 0, y: 0, heading_deg: 0 } } },
        status: 400, field: 'vehicle.name',
      },
      { what: 'an aircraft removed that is not in the team', body: { kind: 'remove_vehicle', name: 'nobody' }, status: 400, field: 'name' },
      { what: 'a time in the past (t = 1 s at step 5)', body: { kind: 'replan', time: 1 }, status: 400, field: 'time' },
      { what: 'a body of 100 KiB', body: big, status: 413, error: /64 KiB/ },
    ];
    for (const c of cases) {
      let r;
      try {
        r = await post(base, '/api/inputs', c.body);
      } catch (e) {
        check(false, `${c.what}: answered`, e.message);
        continue;
      }
      const j = r.json;
      let ok = r.status === c.status && j && typeof j.error === 'string' && j.error.length > 0;
      if (ok && c.field !== undefined) ok = j.field === c.field && j.error.includes(c.field);
      if (ok && c.error) ok = c.error.test(j.error);
      check(ok, `${c.what}: ${r.status}${j ? ` field "${j.field}": ${j.error.slice(0, 90)}` : ''}`,
        `expected ${c.status}${c.field ? ` with field "${c.field}"` : ''}, got ${r.status} ${r.text.slice(0, 300)}`);
    }
    // Bad control requests too.
    for (const [what, body, field] of [
      ['control: speed -1', { speed: -1 }, 'speed'],
      ['control: step 0', { step: 0 }, 'step'],
      ['control: an unknown field', { fast: true }, 'fast'],
    ]) {
      const r = await post(base, '/api/control', body);
      check(r.status === 400 && r.json && r.json.field === field, `${what}: ${r.status} field "${r.json?.field}"`, r.text);
    }
    const r404 = await get(base, '/api/nothing');
    check(r404.status === 404 && r404.json && /no such/.test(r404.json.error), `an unknown path: ${r404.status} with a JSON error`, r404.text);

    // How long one request takes on a kept-alive connection (what a page's fetches see): a figure
    // to read, not a check.
    const times = [];
    for (let i = 0; i < 20; i++) {
      const t = performance.now();
      await get(base, '/api/state');
      times.push(performance.now() - t);
    }
    times.sort((x, y) => x - y);
    console.log(`  note  GET /api/state on a kept-alive connection: median ${times[10].toFixed(1)} ms, max ${times[19].toFixed(1)} ms (20 requests)`);
    await sleep(200);  // anything wrongly taken would be applied by now
    const after = await exactBelief(base);
    const stateAfter = await state(base);
    const historyAfter = await history(base);
    check(after.step === before.step && Buffer.compare(after.bytes, before.bytes) === 0 && after.outside === before.outside,
      `the exact belief (f64, ${after.cells.length} cells) after the refused requests equals the one before, bit for bit`);
    const { searchers: s1, ...rest1 } = stateBefore;
    const { searchers: s2, ...rest2 } = stateAfter;
    check(JSON.stringify(rest1) === JSON.stringify(rest2) && JSON.stringify(s1) === JSON.stringify(s2),
      `the state is unchanged (step ${stateAfter.step}, ${stateAfter.inputs} inputs)`, { before: rest1, after: rest2 });
    check(historyAfter.inputs.length === historyBefore.inputs.length,
      `no input was recorded (${historyAfter.inputs.length} in the history)`);
    const logLines = fs.readFileSync(path.join(work, 'bad', 'inputs.jsonl'), 'utf8').trim().split('\n');
    check(logLines.filter((l) => l.includes('"input"')).length === 0, 'no input was written to the log');

    // The flood: 400 valid inputs at once, over 64 connections. The server takes 200 a second in
    // bursts of 200 (a token bucket), so of n answered within t seconds at most 200 + 200 t are taken.
    const n = 400;
    const floodAgent = new http.Agent({ keepAlive: true, maxSockets: 64 });
    const postFlood = (body) => jsonRequest(base, 'POST', '/api/inputs', body, { agent: floodAgent })
      .catch((e) => ({ status: 0, text: e.message }));
    const t0 = performance.now();
    const flood = await Promise.all(Array.from({ length: n }, () => postFlood({ kind: 'replan' })));
    const seconds = (performance.now() - t0) / 1000;
    floodAgent.destroy();
    const counts = {};
    for (const r of flood) counts[r.status] = (counts[r.status] || 0) + 1;
    const accepted = flood.filter((r) => r.status === 202).map((r) => r.json.id);
    const throttled = flood.filter((r) => r.status === 429);
    check(flood.every((r) => r.status === 202 || r.status === 429), `a flood of ${n} replans at once, answered in ${seconds.toFixed(2)} s: ${JSON.stringify(counts)}`, counts);
    check(accepted.length <= 200 + 200 * seconds + 1, `the rate limit holds: ${accepted.length} taken <= 200 + 200/s x ${seconds.toFixed(2)} s`);
    if (seconds < 1.0 || throttled.length > 0) {
      const byRate = throttled.filter((r) => /200 inputs a second/.test(r.json?.error ?? ''));
      check(byRate.length > 0 && throttled.every((r) => r.json && r.json.error === r.json.constraint && /200 inputs a second|wait to be applied/.test(r.json.error)),
        `${throttled.length} refused with 429 and a clear error (${byRate.length} for the rate): "${byRate[0]?.json?.error}"`);
    } else {
      console.log(`  note  no 429: the server took the flood at ${(accepted.length / seconds).toFixed(0)} inputs/s only, within its limit (each input is synced to the log and, applied, sends a belief)`);
    }
    check(new Set(accepted).size === accepted.length, `the ${accepted.length} accepted ids are distinct`);
    const h = await allApplied(base, accepted);
    const seen = new Map();
    for (const i of h.inputs) seen.set(i.id, (seen.get(i.id) || 0) + 1);
    const missing = accepted.filter((id) => seen.get(id) !== 1);
    check(missing.length === 0 && h.inputs.length === accepted.length,
      `every accepted id is in /api/history exactly once (${h.inputs.length} inputs there)`, { missing: missing.slice(0, 10) });
    check(h.inputs.every((i) => i.status === 'applied'), 'all of them applied');
    const sorted = [...accepted].sort((x, y) => x - y);
    check(JSON.stringify(h.inputs.map((i) => i.id)) === JSON.stringify(sorted), 'the history lists them in the order of their ids');
    const logged = fs.readFileSync(path.join(work, 'bad', 'inputs.jsonl'), 'utf8').trim().split('\n')
      .map((l) => JSON.parse(l)).filter((r) => r.id !== undefined).map((r) => r.id);
    check(JSON.stringify(logged) === JSON.stringify(sorted), `the log holds the ${logged.length} accepted inputs, and no other`);

    // More than 100 waiting: inputs for later (t + 1000 s) pile up until the server refuses them.
    await sleep(1100);  // the bucket fills again
    const later = (await state(base)).time + 1000;
    const waiting = [];
    for (let i = 0; i < 110; i++) waiting.push(await post(base, '/api/inputs', { kind: 'replan', time: later }));
    const taken = waiting.filter((r) => r.status === 202).length;
    const full = waiting.filter((r) => r.status === 429);
    check(taken === 100 && full.length === 10 && /wait to be applied/.test(full[0].json?.error ?? ''),
      `110 inputs for t + 1000 s: ${taken} taken, ${full.length} refused with 429: "${full[0]?.json?.error}"`);
    const s = await state(base);
    check(s.pending === 100, `100 inputs wait (state.pending = ${s.pending})`);
  } finally {
    const code = await stopServer(server);
    check(code === 0, `SIGINT stops the server with exit status 0 (got ${code})`);
  }
}

// ---------------------------------------------------------------------------------------------
// (b) A crash and a restart from the log

async function crashAndResume() {
  console.log('(b) restart from the log after a crash (SIGKILL, then --resume)');
  const out = path.join(work, 'resume');
  let server = await startServer(out, ['--speed', '0']);
  let base = server.base;
  const ids = [];
  try {
    await fly(base, 10);
    const scenario = (await get(base, '/api/scenario')).json;
    const g = scenario.grid;
    const inside = (x, y) => x >= g.x_min && x <= g.x_min + g.nx * g.cell_size && y >= g.y_min && y <= g.y_min + g.ny * g.cell_size;
    const cx = g.x_min + (g.nx * g.cell_size) / 2;
    const cy = g.y_min + (g.ny * g.cell_size) / 2;
    // The added aircraft starts at (0, 0) where that is on the grid (both examples), else at its centre.
    const [sx, sy] = inside(0, 0) ? [0, 0] : [Math.round(cx), Math.round(cy)];
    const inputs = [
      { kind: 'sighting', weight: 0.3, prior: { mean: [cx + 1000, cy + 500], sigma: 300 } },
      { kind: 'area_searched', pod: 0.8, unit: 'lifeboat', area: { type: 'rectangle', min: [cx - 1000, cy - 1000], max: [cx + 1000, cy + 1000] } },
      { kind: 'add_vehicle', vehicle: { name: 'radar-3', speed: 50, max_turn_rate: 1.1607, start: { x: sx, y: sy, heading_deg: 90 } } },
    ];
    for (const input of inputs) {
      const r = await post(base, '/api/inputs', input);
      check(r.status === 202, `${input.kind} accepted: ${r.status} ${r.text}`);
      if (r.status === 202) ids.push(r.json.id);
    }
    await allApplied(base, ids);
    const before = await fly(base, 10);
    const beliefBefore = await exactBelief(base);
    const historyBefore = await history(base);
    check(before.step === 20 && before.searchers.some((s) => s.name === 'radar-3'),
      `flew to step ${before.step} with ${before.searchers.map((s) => s.name).join(', ')}`);
    server.child.kill('SIGKILL');
    await new Promise((r) => (server.child.exitCode !== null || server.child.signalCode !== null ? r() : server.child.once('exit', r)));
    check(server.child.signalCode === 'SIGKILL', 'the server was killed with SIGKILL');

    const refused = await startServer(out, ['--speed', '0']).then(
      (s) => { stopServer(s); return false; }, (e) => /--resume/.test(e.message));
    check(refused, 'a second start on the same --out without --resume is refused, naming --resume');

    const t0 = Date.now();
    server = await startServer(out, ['--speed', '0', '--resume']);
    base = server.base;
    const after = await state(base);
    check(after.step === before.step, `after --resume the step is the same (${after.step}; replayed in ${Date.now() - t0} ms: ${server.stdout().split('\n')[0]})`);
    const beliefAfter = await exactBelief(base);
    let maxDiff = 0;
    for (let i = 0; i < beliefAfter.cells.length; i++) maxDiff = Math.max(maxDiff, Math.abs(beliefAfter.cells[i] - beliefBefore.cells[i]));
    const identical = Buffer.compare(beliefAfter.bytes, beliefBefore.bytes) === 0;
    check(beliefAfter.cells.length === beliefBefore.cells.length && maxDiff <= 1e-12,
      `the exact beliefs agree: max |difference| ${maxDiff.toExponential(3)} over ${beliefAfter.cells.length} cells${identical ? ' (identical bit for bit)' : ''}`);
    check(Math.abs(beliefAfter.outside - beliefBefore.outside) <= 1e-12, `the mass off the grid agrees (${beliefAfter.outside})`);
    const pick = (s) => s.searchers.map(({ name, x, y, heading, status, detected }) => ({ name, x, y, heading, status, detected }));
    check(JSON.stringify(pick(after)) === JSON.stringify(pick(before)),
      `the searchers agree (names, positions, headings, statuses, shares: ${after.searchers.map((s) => s.name).join(', ')})`,
      { before: pick(before), after: pick(after) });
    check(JSON.stringify(after.searchers.map((s) => s.planned)) === JSON.stringify(before.searchers.map((s) => s.planned)),
      'their planned paths agree');
    check(after.cumulative_pod === before.cumulative_pod, `the cumulative POD agrees (${after.cumulative_pod})`);
    const historyAfter = await history(base);
    const keep = (i) => ({ id: i.id, kind: i.kind, apply_at_step: i.apply_at_step, status: i.status, outcome: i.outcome });
    check(ids.every((id) => historyAfter.inputs.some((i) => i.id === id && i.status === 'applied')),
      `the accepted inputs ${ids.join(', ')} are all in /api/history, applied`);
    check(JSON.stringify(historyAfter.inputs.map(keep)) === JSON.stringify(historyBefore.inputs.map(keep)),
      'the history\'s inputs (ids, steps, outcomes) are those before the crash', { before: historyBefore.inputs.map(keep), after: historyAfter.inputs.map(keep) });
    check(JSON.stringify(historyAfter.steps) === JSON.stringify(historyBefore.steps), 'the history\'s steps agree');

    const r = await post(base, '/api/inputs', { kind: 'false_alarm', pod: 0.5, contact: { mean: [cx, cy], sigma: 400 } });
    check(r.status === 202 && r.json.id > Math.max(...ids), `an input after the restart is accepted with a new id (${r.text})`);
    if (r.status === 202) {
      const h = await allApplied(base, [r.json.id]);
      const rec = h.inputs.find((i) => i.id === r.json.id);
      check(rec.status === 'applied', `and applied: "${rec.outcome}"`);
      const changed = await exactBelief(base);
      check(Buffer.compare(changed.bytes, beliefAfter.bytes) !== 0, 'and it changed the belief');
    }
    const s = await fly(base, 3);
    check(s.step === 23, `the resumed search flies on (step ${s.step})`);
  } finally {
    const code = await stopServer(server);
    check(code === 0, `SIGINT stops the resumed server with exit status 0 (got ${code})`);
  }
}

// ---------------------------------------------------------------------------------------------
// (c) Several pages, one order

async function oneOrder() {
  console.log('(c) two watching pages see the inputs in the same order');
  const server = await startServer(path.join(work, 'order'), ['--speed', '10', '--quiet']);
  const base = server.base;
  const pages = [watch(base), watch(base)];
  try {
    await waitFor('both pages to receive the first state', async () => pages.every((p) => p.events.includes('state')));
    const kinds = [
      { kind: 'replan' },
      { kind: 'sighting', weight: 0.1, prior: { mean: [0, 0], sigma: 500 } },
      { kind: 'false_alarm', pod: 0.3, contact: { mean: [500, 0], sigma: 300 } },
      { kind: 'area_searched', pod: 0.5, area: { type: 'rectangle', min: [-500, -500], max: [500, 500] } },
    ];
    // Three senders at once, so that the order is the server's, not one client's.
    const ids = [];
    await Promise.all([0, 1, 2].map(async (k) => {
      for (let i = 0; i < 10; i++) {
        const r = await post(base, '/api/inputs', kinds[(i + k) % kinds.length]);
        if (r.status === 202) ids.push(r.json.id);
      }
    }));
    check(ids.length === 30, `30 inputs from three senders at once accepted (${ids.length})`);
    await waitFor('both pages to see every input applied', async () =>
      pages.every((p) => ids.every((id) => p.inputs.some((i) => i.id === id && i.status === 'applied'))), 30000);
    const seq = pages.map((p) => p.inputs.map((i) => `${i.id}:${i.status}`));
    check(JSON.stringify(seq[0]) === JSON.stringify(seq[1]),
      `both pages saw the same ${seq[0].length} input events in the same order`, { a: seq[0], b: seq[1] });
    const applied = pages.map((p) => p.inputs.filter((i) => i.status === 'applied').map((i) => i.id));
    const sorted = [...ids].sort((a, b) => a - b);
    check(JSON.stringify(applied[0]) === JSON.stringify(sorted), 'inputs are applied in the order of their ids, each once');
    for (const [k, p] of pages.entries()) {
      const accepted = p.inputs.filter((i) => i.status === 'waiting').map((i) => i.id);
      check(JSON.stringify([...accepted].sort((a, b) => a - b)) === JSON.stringify(sorted),
        `page ${k + 1} saw each input once when accepted (${accepted.length}) and once when applied (${applied[k].length})`);
    }
    // A page that joins late reads the same order from the history.
    const h = await history(base);
    check(JSON.stringify(h.inputs.map((i) => i.id)) === JSON.stringify(applied[0]), 'and /api/history lists the same order');
  } finally {
    for (const p of pages) p.close();
    const code = await stopServer(server);
    check(code === 0, `SIGINT stops the server with exit status 0 (got ${code})`);
  }
}

// ---------------------------------------------------------------------------------------------

console.log(`castaway: ${CASTAWAY}\nscenario: ${SCENARIO}\nout:      ${work}`);
const started = Date.now();
try {
  await badRequests();
  await crashAndResume();
  await oneOrder();
} catch (e) {
  failures += 1;
  console.log(`  FAIL  ${e.stack || e}`);
}
agent.destroy();
console.log(`${checks - failures} of ${checks} checks passed, ${failures} failed (${((Date.now() - started) / 1000).toFixed(1)} s)`);
if (failures === 0 && !process.env.KEEP) fs.rmSync(work, { recursive: true, force: true });
process.exit(failures === 0 ? 0 : 1);
