// The search console: follows one live search of `castaway serve` and sends the coordinator's
// inputs. The page keeps its own record of the search (P_k over time, each aircraft's share and
// track, the inputs) built from /api/history and extended by each event, so that the time slider
// can look back over it.
import './style.css';
import { api, downloads, followEvents } from './api.js';
import { readBelief, cellAt, cellProbability } from './belief.js';
import { PkChart } from './chart.js';
import { InputForms } from './forms.js';
import { makeFrame, formatLatLon } from './geo.js';
import { SearchMap, escapeHtml, inputFields } from './map.js';
import { viridisGradient } from './colormap.js';

const $ = (id) => document.getElementById(id);

/** What the page knows of the search. */
const record = {
  scenario: null,
  times: [0], // mission time of each step recorded, step 0 (the start) first
  stepsAt: [0], // the step of each entry of `times`
  pod: [0], // the team's cumulative P_k at each
  shares: new Map(), // aircraft name -> [detected share at each entry]
  tracks: new Map(), // aircraft name -> [[step, x, y], ...]
  inputs: new Map(), // id -> the log's input record (with its status)
  state: null, // the latest `state`
  belief: null, // the latest belief received (decoded)
  shown: null, // the belief on the map now
  beliefEvents: 0,
  beliefsRendered: 0,
  view: { live: true, step: null, key: 'live' }, // looking back: the step looked at
  done: false,
};

let map;
let chart;
let forms;
let events;
let frame = null;

async function start() {
  try {
    record.scenario = await api.scenario();
  } catch (err) {
    setConnection('error', `cannot read the scenario: ${err.message}`);
    return;
  }
  const s = record.scenario;
  document.title = `${s.name} · castaway search console`;
  $('scenario-name').textContent = s.name;
  if (s.description) $('scenario-name').title = s.description;
  frame = makeFrame(s.origin);

  map = new SearchMap($('map'), s, {
    positionOf,
    onHover: hover,
  });
  addLegend();
  chart = new PkChart($('pk-chart'), { duration: s.duration, startTime: s.start_time });
  forms = new InputForms($('forms'), $('input-kind'), {
    picker: map,
    send: (input) => api.sendInput(input),
  });
  setupControls();
  setupTimeline();
  if (s.speed !== undefined) $('speed-input').value = String(s.speed);
  forms.setAircraft(s.searchers ?? []);
  renderDownloads(s.searchers ?? []);

  // A hook for the browser tests and for the curious: where a local position is on screen.
  window.castawayConsole = { map: map.map, containerPoint: (x, y) => map.containerPoint(x, y), record };

  events = followEvents({
    open: ({ reconnected }) => {
      setConnection('live', 'live');
      if (reconnected) loadHistory();
    },
    error: (readyState) => {
      if (record.done) return;
      setConnection('lost', readyState === EventSource.CLOSED ? 'disconnected' : 'reconnecting…');
    },
    state: onState,
    belief: (data) => {
      record.beliefEvents += 1;
      document.body.dataset.beliefEvents = String(record.beliefEvents);
      onBelief(data);
    },
    input: onInput,
    end: finish,
  });
  await loadHistory();
  try {
    onState(await api.state());
    if (!record.belief) onBelief(await api.belief());
  } catch (err) {
    setConnection('error', err.message);
  }
}

/**
 * The mission is over (the `end` event, or a state that says so for a page that joined late):
 * nothing more will come, so the events are closed and the last belief and history read once;
 * the page keeps the record for looking back.
 */
async function finish() {
  if (record.finished) return;
  record.finished = true;
  record.done = true;
  events?.close();
  await loadHistory();
  try {
    onBelief(await api.belief());
    setConnection('ended', 'mission over');
  } catch (err) {
    setConnection('error', err.message);
  }
}

// ---- the record ----

async function loadHistory() {
  let hist;
  try {
    hist = await api.history();
  } catch (err) {
    setConnection('error', `cannot read the history: ${err.message}`);
    return;
  }
  const steps = hist.steps ?? [];
  record.times = [0, ...steps.map((e) => e.time)];
  record.stepsAt = [0, ...steps.map((e) => e.step)];
  record.pod = [0, ...steps.map((e) => e.cumulative_pod)];
  record.shares = sharesOf(hist);
  record.tracks = new Map((hist.tracks ?? []).map((t) => [t.name, t.points.map(([x, y], k) => [k, x, y])]));
  for (const rec of hist.inputs ?? []) mergeInput(rec);
  if (record.state) {
    const st = record.state;
    record.state = null;
    onState(st); // a state newer than the history extends it again
  }
  renderInputs();
  renderAll();
}

/**
 * Each aircraft's share of P_k at each recorded step, from the history's `shares`. The interface
 * says "detected: per step"; castaway's tracks hold each step's share of p_k (they sum to the
 * aircraft's share of P_k), so they are summed here, unless they already are the running totals
 * (their last values then add up to the team's last P_k).
 */
function sharesOf(hist) {
  const shares = hist.shares ?? [];
  const pod = hist.steps?.length ? hist.steps[hist.steps.length - 1].cumulative_pod : 0;
  const sumOfLast = shares.reduce((a, sh) => a + (sh.detected.at(-1) ?? 0), 0);
  const sumOfAll = shares.reduce((a, sh) => a + sh.detected.reduce((b, v) => b + v, 0), 0);
  const running = Math.abs(sumOfLast - pod) < Math.abs(sumOfAll - pod);
  return new Map(shares.map((sh) => {
    let total = 0;
    const cumulative = running ? sh.detected : sh.detected.map((v) => (total += v));
    return [sh.name, [0, ...cumulative]];
  }));
}

function onState(st) {
  const prev = record.state;
  if (prev && st.step < prev.step) return; // an older answer overtaken by an event
  record.state = st;
  if (st.done) {
    record.done = true;
    setTimeout(finish, 0); // after this state is drawn
  }
  const last = record.stepsAt[record.stepsAt.length - 1];
  if (st.step > last) {
    record.stepsAt.push(st.step);
    record.times.push(st.time);
    record.pod.push(st.cumulative_pod);
    const n = record.stepsAt.length;
    for (const sr of st.searchers) {
      let share = record.shares.get(sr.name);
      if (!share) {
        share = [];
        record.shares.set(sr.name, share);
      }
      while (share.length < n - 1) share.push(share.length ? share[share.length - 1] : 0);
      share.push(sr.detected ?? 0);
    }
  }
  for (const sr of st.searchers) {
    let track = record.tracks.get(sr.name);
    if (!track) {
      track = [];
      record.tracks.set(sr.name, track);
    }
    const lastPoint = track[track.length - 1];
    if (!lastPoint || st.step > lastPoint[0]) track.push([st.step, sr.x, sr.y]);
  }
  const names = st.searchers.map((sr) => sr.name);
  forms.setAircraft(names);
  renderDownloads(names);
  document.body.dataset.step = String(st.step);
  document.body.dataset.paused = String(st.paused);
  document.body.dataset.done = String(st.done);
  renderAll();
}

function onBelief(data) {
  let belief;
  try {
    belief = readBelief(data);
  } catch (err) {
    console.warn(err.message); // eslint-disable-line no-console
    return;
  }
  if (record.belief && belief.step < record.belief.step) return;
  record.belief = belief;
  if (record.view.live) showBelief(belief);
}

function onInput(rec) {
  mergeInput(rec);
  renderInputs();
}

function mergeInput(rec) {
  if (rec.id === undefined || rec.kind === 'clock') return;
  const old = record.inputs.get(rec.id);
  record.inputs.set(rec.id, { ...old, ...rec });
}

// ---- drawing ----

function showBelief(belief) {
  record.shown = belief;
  map.showBelief(belief);
  record.beliefsRendered += 1;
  document.body.dataset.beliefsRendered = String(record.beliefsRendered);
  document.body.dataset.beliefStep = String(belief.step);
  document.body.dataset.beliefMax = String(belief.max);
  $('legend-max').textContent = `${formatP(belief.max)} per cell`;
  $('legend-outside').textContent = belief.outside ? `off the grid: ${formatPercent(belief.outside)}` : '';
  if (lastHover) hover(lastHover.x, lastHover.y);
  renderAll(); // the time label names the map's own step
}

let frameRequested = false;
let lastInputsView = 'live';
function renderAll() {
  if (frameRequested) return;
  frameRequested = true;
  requestAnimationFrame(() => {
    frameRequested = false;
    renderAircraft();
    if (record.view.key !== lastInputsView) {
      lastInputsView = record.view.key;
      renderInputs();
    }
    renderChart();
    renderClock();
    renderTimeline();
  });
}

/** The index of the last recorded entry at or before `step`. */
function entryAt(step) {
  const s = record.stepsAt;
  let lo = 0;
  let hi = s.length - 1;
  if (step >= s[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (s[mid] <= step) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

function renderAircraft() {
  const st = record.state;
  if (!st) return;
  const cut = record.view.live ? Infinity : record.view.step;
  const tbody = $('aircraft-table').tBodies[0];
  const rows = [];
  const k = record.view.live ? record.stepsAt.length - 1 : entryAt(cut);
  for (const sr of st.searchers) {
    const full = record.tracks.get(sr.name) ?? [];
    const track = cut === Infinity ? full : full.filter((p) => p[0] <= cut);
    let { x, y, heading, status } = sr;
    if (cut !== Infinity) {
      const last = track[track.length - 1];
      const before = track[track.length - 2];
      if (last) [, x, y] = last;
      if (last && before && (last[1] !== before[1] || last[2] !== before[2])) {
        heading = Math.atan2(last[2] - before[2], last[1] - before[1]);
      }
      status = track.length ? 'looking back' : 'not yet';
    }
    map.setAircraft({
      name: sr.name, x, y, heading, status,
      track: track.map((p) => [p[1], p[2]]),
      planned: cut === Infinity ? sr.planned : [],
    });
    const share = record.shares.get(sr.name)?.[k] ?? sr.detected;
    rows.push(`<tr data-name="${escapeHtml(sr.name)}"><th scope="row"><span class="swatch" style="background:${map.colourOf(sr.name)}"></span>${escapeHtml(sr.name)}</th>`
      + `<td>${escapeHtml(sr.status)}</td><td>${formatPercent(share ?? 0)}</td></tr>`);
  }
  tbody.innerHTML = rows.join('');
}

function renderChart() {
  const names = [...record.shares.keys()];
  const k = record.view.live ? record.stepsAt.length - 1 : entryAt(record.view.step);
  const shares = names.map((name) => ({ name, colour: map.colourOf(name), detected: record.shares.get(name) }));
  const cursorTime = record.view.live ? null : record.view.step * record.scenario.dt;
  chart.draw({ times: record.times, pod: record.pod, shares, cursorTime });
  const pod = record.pod[k] ?? 0;
  const parts = names.map((n) => `${n} ${formatPercent(record.shares.get(n)?.[k] ?? 0)}`);
  $('pk-value').textContent = formatPercent(pod);
  $('pk-chart').setAttribute('aria-label', `P_k ${formatPercent(pod)} at step ${record.stepsAt[k]}: ${parts.join(', ')}`);
  $('pk-chart').dataset.points = String(record.times.length);
}

function renderClock() {
  const st = record.state;
  if (!st) return;
  const utc = st.utc ? ` · ${st.utc.slice(11, 19)} UTC` : '';
  const status = st.done ? ' · over' : st.paused ? ' · paused' : (st.speed !== undefined ? ` · ×${st.speed}` : '');
  $('clock').textContent = `t ${hms(st.time)} · step ${st.step}/${st.total_steps}${utc}${status}`;
  const pause = $('pause-button');
  pause.textContent = st.paused ? 'Resume' : 'Pause';
  pause.setAttribute('aria-pressed', String(!!st.paused));
  pause.disabled = !!st.done;
  $('step-button').disabled = !st.paused || !!st.done;
  const speed = $('speed-input');
  if (document.activeElement !== speed && st.speed !== undefined) speed.value = String(st.speed);
}

// ---- looking back ----

function setupTimeline() {
  const slider = $('time-slider');
  let timer = null;
  slider.addEventListener('input', () => {
    const step = Number(slider.value);
    const now = record.state?.step ?? 0;
    if (step >= now) {
      goLive();
      return;
    }
    record.view = { live: false, step, key: `past-${step}` };
    document.body.dataset.view = 'past';
    document.body.dataset.viewStep = String(step);
    $('live-button').disabled = false;
    renderAll();
    clearTimeout(timer);
    timer = setTimeout(() => loadPast(step), 120);
  });
  $('live-button').addEventListener('click', goLive);
}

async function loadPast(step) {
  try {
    const belief = readBelief(await api.belief(step));
    if (!record.view.live && record.view.step === step) showBelief(belief);
  } catch (err) {
    $('time-label').textContent = `step ${step}: ${err.message}`;
  }
}

function goLive() {
  record.view = { live: true, step: null, key: 'live' };
  document.body.dataset.view = 'live';
  delete document.body.dataset.viewStep;
  $('live-button').disabled = true;
  if (record.belief) showBelief(record.belief);
  renderAll();
}

function renderTimeline() {
  const st = record.state;
  if (!st) return;
  const slider = $('time-slider');
  slider.max = String(st.step);
  const label = $('time-label');
  if (record.view.live) {
    slider.value = String(st.step);
    label.textContent = 'live';
    slider.setAttribute('aria-valuetext', `live, step ${st.step}`);
  } else {
    const step = record.view.step;
    const t = step * record.scenario.dt;
    const utc = record.scenario.start_time
      ? ` · ${new Date(Date.parse(record.scenario.start_time) + t * 1000).toISOString().slice(11, 19)} UTC` : '';
    const shown = record.shown && record.shown.step !== step ? ` (map of step ${record.shown.step})` : '';
    label.textContent = `step ${step} · t ${hms(t)}${utc}${shown}`;
    slider.setAttribute('aria-valuetext', label.textContent);
  }
}

// ---- the clock's controls ----

function setupControls() {
  const send = async (command) => {
    const err = $('control-error');
    err.textContent = '';
    const res = await api.control(command);
    if (!res.ok) err.textContent = res.body?.error ?? `HTTP ${res.status}`;
    else if (res.body?.step !== undefined) onState(res.body);
  };
  $('pause-button').addEventListener('click', () => send({ paused: !record.state?.paused }));
  $('step-button').addEventListener('click', () => {
    const n = Number($('step-count').value);
    send({ step: Number.isFinite(n) && n > 0 ? Math.round(n) : 1 });
  });
  const setSpeed = () => {
    const v = Number($('speed-input').value);
    if (!Number.isFinite(v) || v < 0) {
      $('control-error').textContent = 'speed: a number ≥ 0 (0 pauses)';
      return;
    }
    send({ speed: v });
  };
  $('speed-button').addEventListener('click', setSpeed);
  $('speed-input').addEventListener('keydown', (e) => {
    if (e.key === 'Enter') setSpeed();
  });
}

// ---- inputs, downloads, hover ----

function renderInputs() {
  const now = record.state?.step ?? 0;
  const list = $('input-log');
  const recs = [...record.inputs.values()].sort((a, b) => a.id - b.id);
  list.replaceChildren(...recs.map((rec) => {
    const li = document.createElement('li');
    const f = inputFields(rec);
    // "waiting", "applied" or "refused" (the search had changed: a vehicle already removed).
    const status = rec.status ?? (rec.apply_at_step <= now ? 'applied' : 'waiting');
    li.dataset.id = String(rec.id);
    li.dataset.kind = rec.kind;
    li.dataset.status = status;
    const who = f.name ?? f.vehicle?.name;
    li.textContent = `#${rec.id} ${rec.kind.replaceAll('_', ' ')}${who ? ` ${who}` : ''}`
      + ` · step ${rec.apply_at_step} · ${status}${rec.outcome ? `: ${rec.outcome}` : ''}`;
    return li;
  }));
  // Looking back, the map shows only the inputs applied by then.
  const cut = record.view.live ? Infinity : record.view.step;
  map.setInputs(recs.filter((rec) => rec.apply_at_step === undefined || rec.apply_at_step <= cut));
}

let downloadNames = null;
function renderDownloads(names) {
  const key = names.join('\n');
  if (key === downloadNames) return;
  downloadNames = key;
  if (!record.scenario.origin) {
    // Routes and maps are written on the Earth: a search in a metric frame alone has none.
    const li = document.createElement('li');
    li.className = 'none';
    li.dataset.testid = 'downloads-none';
    li.textContent = 'None: routes and maps need a scenario with positions on the Earth (geography:).';
    $('downloads').replaceChildren(li);
    return;
  }
  const items = [];
  for (const name of names) {
    items.push(link(downloads.plan(name), `${name}.plan`, `download-plan-${name}`, 'QGroundControl plan'));
    items.push(link(downloads.waypoints(name), `${name}.waypoints`, `download-waypoints-${name}`, 'MAVLink waypoints'));
  }
  for (const file of ['search.geojson', 'search.kml', 'belief.nc']) {
    items.push(link(downloads.output(file), file, `download-${file}`, null));
  }
  $('downloads').replaceChildren(...items);
}

function link(href, file, testid, what) {
  const li = document.createElement('li');
  const a = document.createElement('a');
  a.href = href;
  a.download = file;
  a.textContent = file;
  a.dataset.testid = testid;
  a.setAttribute('data-testid', testid);
  li.append(a);
  if (what) li.append(` (${what})`);
  return li;
}

let lastHover = null;
function hover(x, y) {
  const out = $('readout');
  if (x === null) {
    lastHover = null;
    out.textContent = 'Point at the map for the cell\'s probability';
    delete out.dataset.p;
    return;
  }
  lastHover = { x, y };
  const b = record.shown;
  const grid = b?.grid ?? record.scenario.grid;
  const cell = cellAt(grid, x, y);
  const geo = frame ? ` · ≈ ${formatLatLon(frame.toLatLon(x, y))}` : '';
  let text = `x ${Math.round(x)} m, y ${Math.round(y)} m${geo}`;
  if (cell && b) {
    const p = cellProbability(b, cell.i, cell.j);
    text += ` · cell (${cell.i}, ${cell.j}) · p ${formatP(p)}`;
    out.dataset.p = String(p);
  } else {
    text += ' · off the grid';
    delete out.dataset.p;
  }
  out.textContent = text;
}

/** A position of an input record, [x, y] or {latitude, longitude}, in the local frame. */
function positionOf(p) {
  if (!p) return null;
  if (Array.isArray(p)) return p;
  if (typeof p.x === 'number') return [p.x, p.y];
  if (frame && typeof p.latitude === 'number') return frame.toXY(p.latitude, p.longitude);
  return null;
}

function addLegend() {
  map.addLegend('<div class="legend-title">Probability per cell</div>'
    + `<div class="legend-bar" style="background:${viridisGradient()}"></div>`
    + '<div class="legend-scale"><span>0</span><span id="legend-max">–</span></div>'
    + '<div class="legend-lines"><span class="l50">50 %</span><span class="l90">90 %</span><span class="l95">95 %</span> regions</div>'
    + '<div id="legend-outside" class="legend-outside"></div>');
}

function setConnection(state, text) {
  const el = $('connection');
  el.dataset.state = state;
  el.textContent = text;
  document.body.dataset.connected = String(state === 'live');
}

// ---- formatting ----

function formatPercent(p) {
  const v = p * 100;
  return `${v < 10 ? v.toFixed(2) : v.toFixed(1)} %`;
}

function formatP(p) {
  if (!Number.isFinite(p)) return '–';
  if (p === 0) return '0';
  return p < 0.001 ? p.toExponential(2) : p.toFixed(4);
}

function hms(t) {
  const s = Math.max(0, Math.round(t));
  const hh = String(Math.floor(s / 3600)).padStart(2, '0');
  const mm = String(Math.floor((s % 3600) / 60)).padStart(2, '0');
  const ss = String(s % 60).padStart(2, '0');
  return `${hh}:${mm}:${ss}`;
}

start();
