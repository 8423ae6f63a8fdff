// What the console's tests share to drive `castaway serve` (docs/console-api.md): start the server
// on a scenario and read where it listens, stop it and collect its exit status and figures, and a
// JSON request over HTTP. Node's own modules only. Used by tools/console-http-test.mjs,
// tools/console-load.mjs and console/tests/browser.mjs.
import { spawn } from 'node:child_process';
import http from 'node:http';

// The servers still running: killed if this process exits first, so that none is left behind.
const running = new Set();
process.on('exit', () => { for (const child of running) child.kill('SIGKILL'); });

/**
 * Starts `castaway serve SCENARIO --port 0 --out OUT ARGS...` and resolves, once it says
 * `castaway serve: listening on http://127.0.0.1:PORT/`, to
 * { child, pid, base ('http://127.0.0.1:PORT'), port, stdout(), stderr() }: stdout() and stderr()
 * are what it wrote so far. Rejects, with what it wrote, when it exits first or does not listen
 * within timeoutMs (it is then killed).
 * Options: args (more arguments for serve), onStderr (called with each piece of its stderr, as
 * well as keeping it), echo (print the command line first), timeoutMs (60 s).
 */
export function startServer({ castaway, scenario, out, args = [], onStderr, echo = false, timeoutMs = 60000 }) {
  const argv = ['serve', scenario, '--port', '0', '--out', out, ...args];
  if (echo) console.log(`$ ${castaway} ${argv.join(' ')}`);
  return new Promise((resolve, reject) => {
    const child = spawn(castaway, argv, { stdio: ['ignore', 'pipe', 'pipe'] });
    running.add(child);
    let stdout = '';
    let stderr = '';
    let settled = false;
    const settle = (f, value) => {
      if (settled) return;
      settled = true;
      clearTimeout(timer);
      f(value);
    };
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      settle(reject, new Error(`castaway serve did not say where it listens within ${timeoutMs / 1000} s: ${stdout}${stderr}`));
    }, timeoutMs);
    child.stdout.setEncoding('utf8');
    child.stdout.on('data', (d) => {
      stdout += d;
      const m = /castaway serve: listening on (http:\/\/[^\s/]+:(\d+))\//.exec(stdout);
      if (m) settle(resolve, { child, pid: child.pid, base: m[1], port: Number(m[2]), stdout: () => stdout, stderr: () => stderr });
    });
    child.stderr.setEncoding('utf8');
    child.stderr.on('data', (d) => {
      stderr += d;
      if (onStderr) onStderr(d);
    });
    child.on('error', (e) => settle(reject, new Error(`castaway serve could not start (${castaway}): ${e.message}`)));
    child.on('exit', (code, signal) => {
      running.delete(child);
      settle(reject, new Error(`castaway serve exited (${code ?? signal}) before listening: ${stdout}${stderr}`));
    });
  });
}

/**
 * Stops a server started by startServer with `signal` (SIGINT: the operator's Ctrl-C), and
 * SIGKILL after killAfterMs if given, and resolves once it has exited to
 * { status (its exit status, or the signal that ended it), stopped (the line
 * `castaway serve: stopped; {...}`, or null), figures (that line's JSON, or null) }.
 * A server that had already exited resolves at once.
 */
export function stopServer(server, { signal = 'SIGINT', killAfterMs } = {}) {
  const { child } = server;
  const result = () => {
    const m = /castaway serve: stopped; (\{.*\})/.exec(server.stdout());
    let figures = null;
    try { figures = m ? JSON.parse(m[1]) : null; } catch { figures = null; }
    return { status: child.exitCode ?? child.signalCode, stopped: m ? m[0] : null, figures };
  };
  return new Promise((resolve) => {
    // 'close' rather than 'exit': its stdout is then read to the end, the figures line included.
    if (child.exitCode !== null || child.signalCode !== null) {
      if (child.stdout.readableEnded || child.stdout.destroyed) return resolve(result());
      return child.once('close', () => resolve(result()));
    }
    const timer = killAfterMs === undefined ? null : setTimeout(() => child.kill('SIGKILL'), killAfterMs);
    child.once('close', () => {
      clearTimeout(timer);
      resolve(result());
    });
    child.kill(signal);
  });
}

/**
 * One request to the server: METHOD base+route with a JSON body (an object, sent as JSON; a
 * string or a Buffer, sent as it is), through `agent` (a kept-alive http.Agent, say; Node's own
 * when not given). Resolves to { status, text, json (undefined when the answer is not JSON),
 * headers, at (performance.now() when the answer had arrived) }; rejects on a network error.
 */
export function request(base, method, route, body, { agent } = {}) {
  return new Promise((resolve, reject) => {
    const data = body === undefined ? undefined : (typeof body === 'string' || Buffer.isBuffer(body) ? body : JSON.stringify(body));
    const req = http.request(`${base}${route}`, {
      method,
      agent,
      headers: data === undefined ? {} : { 'Content-Type': 'application/json', 'Content-Length': Buffer.byteLength(data) },
    }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => {
        const text = Buffer.concat(chunks).toString('utf8');
        let json;
        try { json = JSON.parse(text); } catch { json = undefined; }
        resolve({ status: res.statusCode, text, json, headers: res.headers, at: performance.now() });
      });
      res.on('error', reject);
    });
    req.on('error', reject);
    if (data !== undefined) req.end(data); else req.end();
  });
}
