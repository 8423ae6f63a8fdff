// The P_k curve: the team's cumulative probability of detection over the mission, drawn by hand
// on a canvas, with each aircraft's share stacked beneath it and a cursor at the step looked at.

const PAD = { left: 44, right: 10, top: 10, bottom: 26 };

export class PkChart {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {object} opts {duration [s], startTime (ISO or null)}
   */
  constructor(canvas, opts) {
    this.canvas = canvas;
    this.opts = opts;
    this.data = null;
    this.pending = false;
    new ResizeObserver(() => this.#schedule()).observe(canvas);
  }

  /**
   * @param {object} data {times: [s], pod: [P_k], shares: [{name, colour, detected: [...]}],
   *                       cursorTime: s or null}
   */
  draw(data) {
    this.data = data;
    this.#schedule();
  }

  #schedule() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.#paint();
    });
  }

  #paint() {
    const { canvas } = this;
    const dpr = window.devicePixelRatio || 1;
    const cssW = canvas.clientWidth;
    const cssH = canvas.clientHeight;
    if (!cssW || !cssH) return;
    if (canvas.width !== Math.round(cssW * dpr) || canvas.height !== Math.round(cssH * dpr)) {
      canvas.width = Math.round(cssW * dpr);
      canvas.height = Math.round(cssH * dpr);
    }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cssW, cssH);

    const d = this.data ?? { times: [], pod: [], shares: [], cursorTime: null };
    const w = cssW - PAD.left - PAD.right;
    const h = cssH - PAD.top - PAD.bottom;
    // The time axis grows with the search (the first minutes would be a sliver of the mission).
    const tLast = d.times.length ? d.times[d.times.length - 1] : 0;
    const tMax = Math.max(1, Math.min(this.opts.duration, Math.max(600, tLast * 1.25, d.cursorTime ?? 0)));
    const pMax = Math.min(1, niceCeil(Math.max(0.01, ...d.pod) * 1.1));
    const X = (t) => PAD.left + (t / tMax) * w;
    const Y = (p) => PAD.top + h - (p / pMax) * h;

    // Axes and grid.
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = '#333';
    ctx.strokeStyle = '#d0d7de';
    ctx.lineWidth = 1;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let k = 0; k <= 4; k += 1) {
      const p = (pMax * k) / 4;
      ctx.beginPath();
      ctx.moveTo(PAD.left, Y(p));
      ctx.lineTo(PAD.left + w, Y(p));
      ctx.stroke();
      ctx.fillText(`${(p * 100).toFixed(pMax < 0.05 ? 1 : 0)} %`, PAD.left - 4, Y(p));
    }
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const tick = niceStep(tMax / 5);
    for (let t = 0; t <= tMax + 1e-9; t += tick) {
      // The last label keeps inside the canvas.
      const label = this.#timeLabel(t);
      const half = ctx.measureText(label).width / 2;
      ctx.fillText(label, Math.min(X(t), cssW - half - 1), PAD.top + h + 5);
      ctx.beginPath();
      ctx.moveTo(X(t), PAD.top + h);
      ctx.lineTo(X(t), PAD.top + h + 3);
      ctx.stroke();
    }

    // Each aircraft's share, stacked from the bottom: together they make P_k.
    const n = d.times.length;
    if (n > 0) {
      const base = new Float64Array(n);
      for (const share of d.shares) {
        const top = Float64Array.from(base, (b, i) => b + (share.detected[i] ?? 0));
        ctx.beginPath();
        for (let i = 0; i < n; i += 1) ctx.lineTo(X(d.times[i]), Y(top[i]));
        for (let i = n - 1; i >= 0; i -= 1) ctx.lineTo(X(d.times[i]), Y(base[i]));
        ctx.closePath();
        ctx.globalAlpha = 0.35;
        ctx.fillStyle = share.colour;
        ctx.fill();
        ctx.globalAlpha = 1;
        base.set(top);
      }
      // The team's P_k.
      ctx.beginPath();
      for (let i = 0; i < n; i += 1) ctx.lineTo(X(d.times[i]), Y(d.pod[i]));
      ctx.strokeStyle = '#0b3d91';
      ctx.lineWidth = 2;
      ctx.stroke();
    }

    // The cursor: the step the map shows.
    if (d.cursorTime != null) {
      ctx.strokeStyle = '#c2185b';
      ctx.lineWidth = 1.5;
      ctx.setLineDash([4, 3]);
      ctx.beginPath();
      ctx.moveTo(X(d.cursorTime), PAD.top);
      ctx.lineTo(X(d.cursorTime), PAD.top + h);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.strokeStyle = '#555';
    ctx.lineWidth = 1;
    ctx.strokeRect(PAD.left, PAD.top, w, h);
  }

  /** Ticks in UTC (hh:mm) when the mission has a start time, else minutes of mission time. */
  #timeLabel(t) {
    if (this.opts.startTime) {
      const d = new Date(Date.parse(this.opts.startTime) + t * 1000);
      return d.toISOString().slice(11, 16);
    }
    return `${Math.round(t / 60)} min`;
  }
}

function niceCeil(v) {
  const e = 10 ** Math.floor(Math.log10(v));
  for (const m of [1, 2, 2.5, 5, 10]) if (m * e >= v) return m * e;
  return 10 * e;
}

function niceStep(v) {
  for (const s of [60, 120, 300, 600, 900, 1200, 1800, 3600, 7200, 10800, 21600, 43200, 86400]) {
    if (s >= v) return s;
  }
  return niceCeil(v);
}
