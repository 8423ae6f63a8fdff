// The console's only link to the search: the HTTP/SSE interface of `castaway serve`
// (docs/console-api.md). Nothing here knows about the page.

const API = '/api';

/** GET a JSON document; throws an Error carrying the server's own `error` text. */
export async function getJSON(path) {
  const res = await fetch(API + path, { headers: { Accept: 'application/json' } });
  const body = await readBody(res);
  if (!res.ok) throw new ApiError(res.status, body);
  return body;
}

/**
 * POST a JSON object. Resolves to {ok, status, body} whatever the status, so that a form can
 * show the server's refusal (400 with `error`, 409 when the mission is over, 413, 429).
 */
export async function postJSON(path, payload) {
  let res;
  try {
    res = await fetch(API + path, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json', Accept: 'application/json' },
      body: JSON.stringify(payload),
    });
  } catch (err) {
    return { ok: false, status: 0, body: { error: `no answer from the server (${err.message})` } };
  }
  return { ok: res.ok, status: res.status, body: await readBody(res) };
}

async function readBody(res) {
  const text = await res.text();
  if (!text) return {};
  try {
    return JSON.parse(text);
  } catch {
    return { error: text };
  }
}

export class ApiError extends Error {
  constructor(status, body) {
    super(body?.error ?? `HTTP ${status}`);
    this.status = status;
    this.body = body;
  }
}

export const api = {
  scenario: () => getJSON('/scenario'),
  state: () => getJSON('/state'),
  history: () => getJSON('/history'),
  /** The belief kept at or before `step` (now when undefined). */
  belief: (step) => getJSON(step === undefined ? '/belief' : `/belief?step=${encodeURIComponent(step)}`),
  sendInput: (input) => postJSON('/inputs', input),
  control: (command) => postJSON('/control', command),
};

export const downloads = {
  plan: (name) => `${API}/routes/${encodeURIComponent(name)}.plan`,
  waypoints: (name) => `${API}/routes/${encodeURIComponent(name)}.waypoints`,
  output: (file) => `${API}/outputs/${file}`,
};

/**
 * Follows /api/events. `handlers` has state, belief, input, end (each given the parsed data),
 * and open({reconnected}) / error(): on every reopening after a loss the page re-reads
 * /api/history, as the interface asks.
 */
export function followEvents(handlers) {
  const source = new EventSource(`${API}/events`);
  let opened = false;
  let lost = false;
  source.addEventListener('open', () => {
    handlers.open?.({ reconnected: opened && lost });
    opened = true;
    lost = false;
  });
  source.addEventListener('error', () => {
    lost = true;
    handlers.error?.(source.readyState);
  });
  for (const name of ['state', 'belief', 'input', 'end']) {
    source.addEventListener(name, (ev) => {
      let data;
      try {
        data = JSON.parse(ev.data);
      } catch {
        return; // a malformed event is dropped; the next one carries the whole state again
      }
      handlers[name]?.(data);
    });
  }
  return source;
}

/**
 * The belief's cells, nx*ny little-endian uint16 in base64, row-major from the south-west cell,
 * as a Uint16Array (value / 65535 * max is the cell's probability).
 */
export function decodeCells(base64, nx, ny) {
  const bin = atob(base64);
  const n = nx * ny;
  if (bin.length !== 2 * n) {
    throw new Error(`belief: ${bin.length} bytes of cells for a ${nx}×${ny} grid (expected ${2 * n})`);
  }
  const out = new Uint16Array(n);
  for (let k = 0, b = 0; k < n; k += 1, b += 2) {
    out[k] = bin.charCodeAt(b) | (bin.charCodeAt(b + 1) << 8);
  }
  return out;
}
