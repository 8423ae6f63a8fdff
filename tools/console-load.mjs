#!/usr/bin/env node
// Load test of castaway serve (docs/console-api.md) on the loopback interface: WATCHERS pages
// watching (/api/events, parsed) while SENDERS senders post inputs for LOAD_SECONDS, on the
// two-aircraft AROME example flown at SPEED times real time. Node's own modules only.
//
//   CASTAWAY=build/castaway node tools/console-load.mjs
// Environment (defaults): CASTAWAY (build/castaway beside this folder), SCENARIO
// (examples/raft-arome-leeway-team.yaml), LOAD_SECONDS (60), WATCHERS (50), SENDERS (10),
// SPEED (10), SEND_MIN_MS / SEND_MAX_MS (200 / 500: each sender waits a uniform time in between
// after each answer), OUT_JSON (a file for the summary), P95_MS (200: the pass mark), KEEP=1.
//
// Measured: (1) inputs lost: every id answered 202 must reach every watcher as `applied` and be
// in /api/history as applied; (2) latency from the 202 reaching its sender to each watcher's
// `applied` event for that id, over all (input, watcher) pairs, and the state events' spacing at
// the watchers; (3) the server's own figures, the `castaway serve: stopped; {...}` line at SIGINT.
// It passes with no input lost, a p95 latency within P95_MS and no watcher disconnected.
import fs from 'node:fs';
import http from 'node:http';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { request as jsonRequest, startServer as serve, stopServer } from './console-serve.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const env = (name, fallback) => (process.env[name] === undefined || process.env[name] === '' ? fallback : process.env[name]);
const CASTAWAY = env('CASTAWAY', path.join(here, '..', 'build', 'castaway'));
const SCENARIO = path.resolve(env('SCENARIO', path.join(here, '..', 'examples', 'raft-arome-leeway-team.yaml')));
const SECONDS = Number(env('LOAD_SECONDS', 60));
const WATCHERS = Number(env('WATCHERS', 50));
const SENDERS = Number(env('SENDERS', 10));
const SPEED = Number(env('SPEED', 10));
const SEND_MIN_MS = Number(env('SEND_MIN_MS', 200));
const SEND_MAX_MS = Number(env('SEND_MAX_MS', 500));
const P95_MS = Number(env('P95_MS', 200));
const SETTLE_MS = 30000;  // after the senders stop: how long the watchers may take to see the last inputs applied

const now = () => performance.now();
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'castaway-load-'));

function quantile(sorted, q) {
  if (sorted.length === 0) return null;
  const i = Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1));
  return sorted[i];
}
function figures(values) {
  const s = Float64Array.from(values).sort();
  return {
    count: s.length,
    min: s.length ? s[0] : null,
    median: quantile(s, 0.5),
    p95: quantile(s, 0.95),
    p99: quantile(s, 0.99),
    max: s.length ? s[s.length - 1] : null,
  };
}
const ms = (v) => (v === null || v === undefined ? 'n/a' : `${v.toFixed(1)} ms`);

// ---------------------------------------------------------------------------------------------
// The server

const startServer = (out) => serve({ castaway: CASTAWAY, scenario: SCENARIO, out, args: ['--speed', String(SPEED)] });

function cpuSeconds(pid) {
  try {
    const fields = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
    return (Number(fields[11]) + Number(fields[12])) / 100;  // utime + stime, in clock ticks of 1/100 s
  } catch {
    return null;
  }
}

const control = new http.Agent({ keepAlive: true, maxSockets: 2 });
const request = (base, method, route, body, agent = control) => jsonRequest(base, method, route, body, { agent });

// ---------------------------------------------------------------------------------------------
// A watching page: server-sent events parsed as they come. Belief events (a few hundred KiB each)
// are counted but not decoded; state and input events are.

class Watcher {
  constructor(base, index) {
    this.index = index;
    this.applied = new Map();   // id -> when its `applied` event arrived
    this.accepted = new Set();  // ids seen `waiting`
    this.inputEvents = 0;
    this.duplicates = 0;
    this.stateTimes = [];
    this.beliefs = 0;
    this.bytes = 0;
    this.disconnects = [];
    this.closing = false;
    this.connected = false;
    this.parts = [];      // the current event's bytes, in chunks
    this.lastByte = -1;   // the last byte of the previous chunk (for a "\n\n" across chunks)
    this.req = http.get(`${base}/api/events`, { agent: false, headers: { Accept: 'text/event-stream' } }, (res) => {
      if (res.statusCode !== 200) {
        this.disconnects.push(`status ${res.statusCode}`);
        res.resume();
        return;
      }
      this.connected = true;
      res.on('data', (chunk) => this.data(chunk, now()));
      res.on('end', () => { if (!this.closing) this.disconnects.push(`the stream ended at ${now().toFixed(0)} ms`); });
      res.on('error', (e) => { if (!this.closing) this.disconnects.push(e.message); });
    });
    this.req.on('error', (e) => { if (!this.closing) this.disconnects.push(e.message); });
  }

  data(chunk, at) {
    this.bytes += chunk.length;
    let from = 0;
    for (;;) {
      let end;
      if (from === 0 && this.lastByte === 10 && chunk[0] === 10 && this.parts.length > 0) {
        end = -1;  // the previous chunk ended with "\n" and this one begins with "\n"
      } else {
        end = chunk.indexOf('\n\n', from);
        if (end < 0) break;
      }
      if (end >= from) this.parts.push(chunk.subarray(from, end));
      this.event(this.parts, at);
      this.parts = [];
      from = end + 2;
      if (from >= chunk.length) break;
    }
    if (from < chunk.length) this.parts.push(chunk.subarray(from));
    this.lastByte = chunk.length > 0 ? chunk[chunk.length - 1] : this.lastByte;
  }

  event(parts, at) {
    const head = (parts.length === 1 ? parts[0] : Buffer.concat(parts.slice(0, 2))).subarray(0, 16).toString('latin1');
    if (!head.startsWith('event: ')) return;  // "retry:", ": alive"
    if (head.startsWith('event: belief')) { this.beliefs += 1; return; }
    if (head.startsWith('event: state')) { this.stateTimes.push(at); return; }
    const text = Buffer.concat(parts).toString('utf8');
    const nl = text.indexOf('\n');
    const name = text.slice(7, nl).trim();
    if (name === 'end') { this.ended = at; return; }
    if (name !== 'input') return;
    const record = JSON.parse(text.slice(nl + 1).replace(/^data: ?/, ''));
    this.inputEvents += 1;
    if (record.status === 'waiting') {
      if (this.accepted.has(record.id)) this.duplicates += 1;
      this.accepted.add(record.id);
    } else {
      if (this.applied.has(record.id)) this.duplicates += 1;
      else this.applied.set(record.id, { at, status: record.status });
    }
  }

  close() {
    this.closing = true;
    this.req.destroy();
  }
}

// ---------------------------------------------------------------------------------------------
// The senders

function randomInput(grid, rand) {
  const w = grid.nx * grid.cell_size;
  const h = grid.ny * grid.cell_size;
  const x = Math.round(grid.x_min + w * (0.25 + 0.5 * rand()));
  const y = Math.round(grid.y_min + h * (0.25 + 0.5 * rand()));
  const r = rand();
  if (r < 0.3) return { kind: 'sighting', weight: 0.02 + 0.1 * rand(), prior: { mean: [x, y], sigma: 300 + 700 * rand() } };
  if (r < 0.6) {
    const half = 300 + Math.round(700 * rand());
    return { kind: 'area_searched', pod: 0.3 + 0.5 * rand(), unit: 'lifeboat', area: { type: 'rectangle', min: [x - half, y - half], max: [x + half, y + half] } };
  }
  if (r < 0.85) return { kind: 'false_alarm', pod: 0.3 + 0.5 * rand(), contact: { mean: [x, y], sigma: 200 + 300 * rand() } };
  return { kind: 'replan' };
}

//! A small seeded generator (mulberry32), so that a run's inputs can be drawn again.
function generator(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

async function sender(base, grid, index, until, log) {
  const agent = new http.Agent({ keepAlive: true, maxSockets: 1 });
  const rand = generator(1000 + index);
  try {
    while (now() < until) {
      const input = randomInput(grid, rand);
      const sent = now();
      let r;
      try {
        r = await request(base, 'POST', '/api/inputs', input, agent);
      } catch (e) {
        log.errors.push(`sender ${index}: ${e.message}`);
        await sleep(100);
        continue;
      }
      if (r.status === 202) log.accepted.push({ id: r.json.id, kind: input.kind, sender: index, sent, answered: r.at });
      else log.refused.push({ status: r.status, error: r.json?.error ?? r.text.slice(0, 200), kind: input.kind });
      log.answer.push(r.at - sent);
      await sleep(SEND_MIN_MS + (SEND_MAX_MS - SEND_MIN_MS) * rand());
    }
  } finally {
    agent.destroy();
  }
}

// ---------------------------------------------------------------------------------------------

async function main() {
  console.log(`castaway serve load test: ${WATCHERS} watching pages, ${SENDERS} senders (one input every ` +
    `${SEND_MIN_MS}-${SEND_MAX_MS} ms each) for ${SECONDS} s, --speed ${SPEED}\n  castaway: ${CASTAWAY}\n  scenario: ${SCENARIO}\n  out:      ${work}`);
  const server = await startServer(path.join(work, 'out'));
  const base = server.base;
  const scenario = (await request(base, 'GET', '/api/scenario')).json;
  const grid = scenario.grid;
  console.log(`  ${scenario.name}: ${grid.nx} x ${grid.ny} cells of ${grid.cell_size} m, ${scenario.searchers.length} aircraft, ` +
    `${scenario.total_steps} steps of ${scenario.dt} s; listening on ${base}`);

  const watchers = Array.from({ length: WATCHERS }, (_, i) => new Watcher(base, i));
  const joinBy = now() + 10000;
  while (now() < joinBy && !watchers.every((w) => w.stateTimes.length > 0 || w.disconnects.length > 0)) await sleep(20);
  const joined = watchers.filter((w) => w.stateTimes.length > 0).length;
  console.log(`  ${joined} of ${WATCHERS} watchers connected and received a state`);

  const stateBefore = (await request(base, 'GET', '/api/state')).json;
  const cpu0 = cpuSeconds(server.pid);
  const client0 = process.cpuUsage();
  const t0 = now();
  const log = { accepted: [], refused: [], errors: [], answer: [] };
  const until = t0 + SECONDS * 1000;
  const progress = setInterval(() => {
    const seen = watchers.reduce((n, w) => n + w.applied.size, 0);
    console.log(`  ${((now() - t0) / 1000).toFixed(0).padStart(3)} s: ${log.accepted.length} inputs taken, ${log.refused.length} refused, ` +
      `${seen} applied events at the watchers`);
  }, 10000);
  await Promise.all(Array.from({ length: SENDERS }, (_, i) => sender(base, grid, i, until, log)));
  clearInterval(progress);
  const sendSeconds = (now() - t0) / 1000;
  const cpu1 = cpuSeconds(server.pid);
  const client1 = process.cpuUsage(client0);
  const stateAfter = (await request(base, 'GET', '/api/state')).json;

  // Every accepted input must reach every watcher, applied.
  const ids = log.accepted.map((a) => a.id);
  const settleBy = now() + SETTLE_MS;
  const missingAt = (w) => ids.filter((id) => !w.applied.has(id));
  while (now() < settleBy && !watchers.every((w) => missingAt(w).length === 0 || w.disconnects.length > 0)) await sleep(50);
  const history = (await request(base, 'GET', '/api/history')).json;
  const inHistory = new Map(history.inputs.map((i) => [i.id, i]));
  for (const w of watchers) w.close();
  const { status: stopCode, stopped, figures: serverFigures } = await stopServer(server, { killAfterMs: 20000 });
  control.destroy();

  // (1) Lost inputs.
  const notInHistory = ids.filter((id) => !inHistory.has(id) || inHistory.get(id).status !== 'applied');
  const lostPairs = watchers.reduce((n, w) => n + missingAt(w).length, 0);
  const lostIds = [...new Set(watchers.flatMap(missingAt))];
  const refusedAtApply = ids.filter((id) => inHistory.get(id)?.status === 'refused');
  const duplicates = watchers.reduce((n, w) => n + w.duplicates, 0);
  const notAnnounced = watchers.reduce((n, w) => n + ids.filter((id) => !w.accepted.has(id)).length, 0);
  // (2) Latency, over (input, watcher) pairs, and the spacing of state events.
  // Also from the POST being sent (the operator's click) to each watcher's event: that includes
  // the wait for the 202, which the log's fdatasync and the mission's step hold up.
  const latency = [];
  const fromSend = [];
  for (const a of log.accepted)
    for (const w of watchers) {
      const seen = w.applied.get(a.id);
      if (seen) {
        latency.push(seen.at - a.answered);
        fromSend.push(seen.at - a.sent);
      }
    }
  const spacing = [];
  for (const w of watchers)
    for (let k = 1; k < w.stateTimes.length; k++)
      if (w.stateTimes[k] > t0 && w.stateTimes[k] <= until) spacing.push(w.stateTimes[k] - w.stateTimes[k - 1]);
  const disconnects = watchers.filter((w) => w.disconnects.length > 0).map((w) => ({ watcher: w.index, why: w.disconnects }));
  const lat = figures(latency);
  const click = figures(fromSend);
  const gap = figures(spacing);
  const answer = figures(log.answer);
  const kinds = {};
  for (const a of log.accepted) kinds[a.kind] = (kinds[a.kind] || 0) + 1;
  const refusedBy = {};
  for (const r of log.refused) refusedBy[r.status] = (refusedBy[r.status] || 0) + 1;
  const mbytes = watchers.reduce((n, w) => n + w.bytes, 0) / 1e6;
  const beliefs = watchers.reduce((n, w) => n + w.beliefs, 0) / Math.max(1, WATCHERS);
  const stepsFlown = stateAfter.step - stateBefore.step;

  const checks = [
    [lostPairs === 0 && notInHistory.length === 0,
      `no input lost: ${ids.length} accepted, each seen applied by all ${WATCHERS} watchers ` +
      `(${lostPairs} (input, watcher) pairs missing, ${lostIds.length} ids) and in /api/history as applied (${notInHistory.length} not)`],
    [lat.p95 !== null && lat.p95 <= P95_MS,
      `update latency p95 ${ms(lat.p95)} <= ${P95_MS} ms (202 at the sender -> 'applied' at each watcher)`],
    [disconnects.length === 0 && joined === WATCHERS, `no watcher disconnected (${disconnects.length}; ${joined} of ${WATCHERS} joined)`],
    [ids.length > 0, `inputs were taken (${ids.length})`],
    [stopCode === 0 && serverFigures !== null, `SIGINT stopped the server with exit status 0 and its figures (${stopCode})`],
  ];

  console.log('\nResults');
  console.log(`  inputs:      ${ids.length} accepted in ${sendSeconds.toFixed(1)} s (${(ids.length / sendSeconds).toFixed(1)}/s: ${JSON.stringify(kinds)}), ` +
    `${log.refused.length} refused ${JSON.stringify(refusedBy)}, ${log.errors.length} send errors; ${refusedAtApply.length} not applicable when due`);
  console.log(`  answers:     202 in median ${ms(answer.median)}, p95 ${ms(answer.p95)}, max ${ms(answer.max)} (POST to its answer)`);
  console.log(`  latency:     ${lat.count} (input, watcher) pairs: median ${ms(lat.median)}, p95 ${ms(lat.p95)}, p99 ${ms(lat.p99)}, max ${ms(lat.max)}, min ${ms(lat.min)}`);
  console.log(`  from send:   the same pairs from the POST sent: median ${ms(click.median)}, p95 ${ms(click.p95)}, p99 ${ms(click.p99)}, max ${ms(click.max)}`);
  console.log(`  state events at the watchers: spacing median ${ms(gap.median)}, p95 ${ms(gap.p95)}, max ${ms(gap.max)} (${gap.count} gaps)`);
  console.log(`  events:      ${beliefs.toFixed(0)} belief events per watcher, ${mbytes.toFixed(0)} MB to all watchers ` +
    `(${(mbytes / sendSeconds).toFixed(1)} MB/s); ${duplicates} duplicate input events, ${notAnnounced} 'waiting' events missing`);
  console.log(`  mission:     ${stepsFlown} steps in ${sendSeconds.toFixed(1)} s (${(stepsFlown / sendSeconds).toFixed(2)}/s at --speed ${SPEED}); ` +
    `server CPU ${cpu0 !== null && cpu1 !== null ? `${((cpu1 - cpu0) / sendSeconds * 100).toFixed(0)} %` : 'n/a'}, ` +
    `this client's CPU ${(((client1.user + client1.system) / 1e6) / sendSeconds * 100).toFixed(0)} % (of one core)`);
  console.log(`  server:      ${stopped ?? `no figures line (stdout: ${server.stdout().slice(-300)})`}`);
  if (disconnects.length > 0) console.log(`  disconnects: ${JSON.stringify(disconnects.slice(0, 5))}`);
  if (lostIds.length > 0) console.log(`  lost ids (first 20): ${lostIds.slice(0, 20).join(', ')}`);
  if (log.refused.length > 0) console.log(`  refused (first 3): ${JSON.stringify(log.refused.slice(0, 3))}`);
  if (log.errors.length > 0) console.log(`  send errors (first 3): ${JSON.stringify(log.errors.slice(0, 3))}`);
  console.log('');
  for (const [ok, what] of checks) console.log(`  ${ok ? 'ok  ' : 'FAIL'}  ${what}`);
  const passed = checks.every(([ok]) => ok);

  const summary = {
    date: new Date().toISOString(),
    host: { cpus: os.cpus().length, model: os.cpus()[0]?.model, platform: `${os.type()} ${os.release()}`, node: process.version },
    command: { castaway: CASTAWAY, scenario: SCENARIO, seconds: SECONDS, watchers: WATCHERS, senders: SENDERS, speed: SPEED, send_ms: [SEND_MIN_MS, SEND_MAX_MS], p95_limit_ms: P95_MS },
    inputs: { accepted: ids.length, per_second: ids.length / sendSeconds, kinds, refused: refusedBy, send_errors: log.errors.length, refused_when_due: refusedAtApply.length },
    lost: { pairs: lostPairs, ids: lostIds.length, not_in_history_applied: notInHistory.length, duplicate_events: duplicates, waiting_events_missing: notAnnounced },
    latency_ms: lat,
    latency_from_send_ms: click,
    answer_ms: answer,
    state_spacing_ms: gap,
    watchers: { joined, disconnects, megabytes: mbytes, belief_events_each: beliefs },
    mission: { steps: stepsFlown, steps_per_second: stepsFlown / sendSeconds, server_cpu_share: cpu0 !== null && cpu1 !== null ? (cpu1 - cpu0) / sendSeconds : null },
    server: serverFigures,
    passed,
  };
  if (process.env.OUT_JSON) fs.writeFileSync(process.env.OUT_JSON, `${JSON.stringify(summary, null, 2)}\n`);
  console.log(`\n${passed ? 'PASSED' : 'FAILED'}${process.env.OUT_JSON ? ` (summary: ${process.env.OUT_JSON})` : ''}`);
  if (passed && !process.env.KEEP) fs.rmSync(work, { recursive: true, force: true });
  return passed;
}

main().then((ok) => process.exit(ok ? 0 : 1), (e) => {
  console.error(`FAILED: ${e.stack || e}`);
  process.exit(1);
});
