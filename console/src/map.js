// The search map: Leaflet in CRS.Simple, one map unit = one metre of the search's local frame
// (lat = y north, lng = x east). No tiles: everything drawn comes from the server.
import L from 'leaflet';
import 'leaflet/dist/leaflet.css';
import { gridBounds, paintBelief } from './belief.js';

const ll = (x, y) => L.latLng(y, x);
const ring = (points) => points.map(([x, y]) => ll(x, y));
/** Any nesting of [x, y] points (a ring, a polygon's rings, a list of polygons) as LatLngs. */
const nested = (v) => (typeof v[0] === 'number' ? ll(v[0], v[1]) : v.map(nested));

/** One colour per aircraft, chosen to stand out on viridis and on the pale sea. */
export const AIRCRAFT_COLOURS = ['#e6194b', '#ff8c00', '#f032e6', '#111111', '#00bcd4', '#8b4513', '#ffffff'];

const REGION_STYLE = {
  50: { color: '#ffffff', weight: 2.5, dashArray: null },
  90: { color: '#ffffff', weight: 2, dashArray: '8 5' },
  95: { color: '#ffffff', weight: 1.5, dashArray: '2 4' },
};

export class SearchMap {
  /**
   * @param {HTMLElement} el the map's container
   * @param {object} scenario /api/scenario
   * @param {object} opts {frame (geo.js or null), positionOf(p) -> [x, y] | null, onHover(x, y | null)}
   */
  constructor(el, scenario, opts) {
    this.scenario = scenario;
    this.opts = opts;
    this.grid = scenario.grid;
    this.aircraft = new Map(); // name -> {colour, marker, track, plan}
    this.canvas = document.createElement('canvas');

    this.map = L.map(el, {
      crs: L.CRS.Simple,
      minZoom: -10,
      maxZoom: 3,
      zoomSnap: 0.25,
      zoomDelta: 0.5,
      attributionControl: false,
      keyboard: true,
    });
    this.map.fitBounds(gridBounds(this.grid), { padding: [8, 8] });
    L.control.scale({ metric: true, imperial: false, maxWidth: 160 }).addTo(this.map);

    this.layers = {
      belief: L.layerGroup(),
      regions: L.layerGroup(),
      land: L.layerGroup(),
      noFly: L.layerGroup(),
      graticule: L.layerGroup(),
      tracks: L.layerGroup(),
      plans: L.layerGroup(),
      aircraft: L.layerGroup(),
      inputs: L.layerGroup(),
      draft: L.layerGroup(),
    };
    for (const layer of Object.values(this.layers)) layer.addTo(this.map);

    // The grid's outline: where the belief lives (a grid that follows the drift moves with it).
    this.outline = L.rectangle(gridBounds(this.grid), {
      color: '#5a6b7a', weight: 1, fill: false, dashArray: '4 4', interactive: false, className: 'grid-outline',
    }).addTo(this.map);

    this.#drawScenario();
    L.control.layers(null, {
      'Probability map': this.layers.belief,
      'Probability regions': this.layers.regions,
      Land: this.layers.land,
      'No-fly zones': this.layers.noFly,
      Graticule: this.layers.graticule,
      'Flown tracks': this.layers.tracks,
      'Planned paths': this.layers.plans,
      'Operator inputs': this.layers.inputs,
    }, { collapsed: true, position: 'topright' }).addTo(this.map);

    this.map.on('mousemove', (e) => opts.onHover?.(e.latlng.lng, e.latlng.lat));
    this.map.on('mouseout', () => opts.onHover?.(null, null));
    this.map.on('click', (e) => this.#pickClick(e.latlng.lng, e.latlng.lat));
    this.map.on('mousemove', (e) => this.#pickMove(e.latlng.lng, e.latlng.lat));
    document.addEventListener('keydown', (e) => this.#pickKey(e));
    this.pickState = null;
    this.banner = document.getElementById('pick-banner');
  }

  /** A box of explanations in the map's corner (the colour scale, the regions' lines). */
  addLegend(html) {
    const legend = L.control({ position: 'bottomright' });
    legend.onAdd = () => {
      const el = L.DomUtil.create('div', 'legend');
      el.id = 'legend';
      el.innerHTML = html;
      L.DomEvent.disableClickPropagation(el);
      return el;
    };
    legend.addTo(this.map);
  }

  /** The pixel of a local-frame position inside the map's container (for the tests' clicks). */
  containerPoint(x, y) {
    const p = this.map.latLngToContainerPoint(ll(x, y));
    return { x: p.x, y: p.y };
  }

  // ---- what does not change: coast, no-fly zones, graticule, datums ----

  #drawScenario() {
    const s = this.scenario;
    // Each entry a ring, or a polygon's rings (outer boundary, then lakes): L.polygon takes both.
    for (const r of s.land ?? []) {
      if (!r?.length) continue;
      L.polygon(nested(r), {
        color: '#8a7a55', weight: 1, fillColor: '#d9c9a3', fillOpacity: 0.9, interactive: false,
      }).addTo(this.layers.land);
    }
    for (const zone of s.no_fly ?? []) {
      const band = zoneBand(zone);
      // The zone's area: `rings` (one polygon) or `polygons` (several, each its rings).
      const area = zone.polygons ?? zone.rings ?? [];
      if (!area.length) continue;
      const poly = L.polygon(nested(area), {
        color: '#d7191c', weight: 2, fillColor: 'url(#no-fly-hatch)', fillOpacity: 0.55, className: 'no-fly',
      }).addTo(this.layers.noFly);
      poly.bindTooltip(`${escapeHtml(zone.name)}${band ? ` (${band})` : ''}`, {
        permanent: true, direction: 'center', className: 'no-fly-label',
      });
    }
    const g = s.graticule ?? {};
    for (const [lines, where] of [[g.parallels ?? [], 'parallel'], [g.meridians ?? [], 'meridian']]) {
      for (const line of lines) {
        if (!line.points?.length) continue;
        L.polyline(ring(line.points), {
          color: '#4d6475', weight: 0.8, opacity: 0.6, interactive: false,
        }).addTo(this.layers.graticule);
        // Parallels are labelled at their west end, meridians at their south end, both inside
        // the grid (the lines run on past it, out of sight).
        const inside = line.points.filter((p) => this.#onGrid(p[0], p[1]));
        const pts = inside.length ? inside : line.points;
        const end = where === 'parallel'
          ? pts.reduce((a, b) => (b[0] < a[0] ? b : a))
          : pts.reduce((a, b) => (b[1] < a[1] ? b : a));
        L.marker(ll(end[0], end[1]), {
          interactive: false,
          keyboard: false,
          icon: L.divIcon({ className: `graticule-label graticule-${where}`, html: escapeHtml(line.label), iconSize: null }),
        }).addTo(this.layers.graticule);
      }
    }
    for (const d of s.datums ?? []) {
      L.circleMarker(ll(d.x, d.y), {
        radius: 6, color: '#000', weight: 2, fillColor: '#ffeb3b', fillOpacity: 1, className: 'datum',
      }).bindTooltip(`Datum: ${escapeHtml(d.label ?? '')}<br>x ${fmtM(d.x)}, y ${fmtM(d.y)}`)
        .addTo(this.layers.inputs);
    }
  }

  #onGrid(x, y) {
    const g = this.grid;
    return x >= g.x_min && y >= g.y_min && x <= g.x_min + g.nx * g.cell_size && y <= g.y_min + g.ny * g.cell_size;
  }

  // ---- the probability map ----

  /** Shows one belief map: its colour layer and its 50/90/95 % regions. */
  showBelief(belief) {
    paintBelief(belief, this.canvas);
    const url = this.canvas.toDataURL('image/png');
    const bounds = gridBounds(belief.grid);
    if (!this.overlay) {
      this.overlay = L.imageOverlay(url, bounds, {
        className: 'belief-layer', interactive: false, opacity: 1,
        alt: 'probability map of the target position',
      }).addTo(this.layers.belief);
      this.overlay.getElement()?.setAttribute('data-testid', 'belief-overlay');
    } else {
      this.overlay.setUrl(url);
      this.overlay.setBounds(L.latLngBounds(bounds));
    }
    this.outline.setBounds(L.latLngBounds(bounds));
    this.overlay.getElement()?.setAttribute('data-step', String(belief.step));

    this.layers.regions.clearLayers();
    for (const level of ['95', '90', '50']) {
      const polygons = belief.regions?.[level];
      if (!polygons?.length) continue;
      const style = REGION_STYLE[level] ?? REGION_STYLE[90];
      L.polygon(nested(polygons), {
        ...style, fill: false, className: `region region-${level}`, interactive: false,
      }).addTo(this.layers.regions);
    }
  }

  // ---- the aircraft ----

  colourOf(name) {
    return this.#aircraftEntry(name).colour;
  }

  #aircraftEntry(name) {
    let a = this.aircraft.get(name);
    if (a) return a;
    const colour = AIRCRAFT_COLOURS[this.aircraft.size % AIRCRAFT_COLOURS.length];
    const el = document.createElement('div');
    el.className = 'aircraft';
    el.setAttribute('data-testid', `aircraft-${name}`);
    el.dataset.name = name;
    el.style.setProperty('--c', colour);
    // Labels stack by aircraft, so that two flying close together stay readable.
    el.style.setProperty('--label-row', String(this.aircraft.size % 4));
    el.innerHTML = '<svg class="aircraft-arrow" viewBox="-12 -12 24 24" aria-hidden="true">'
      + '<path d="M11 0 L-8 -7 L-4 0 L-8 7 Z"/></svg><span class="aircraft-label"></span>';
    const marker = L.marker(ll(0, 0), {
      icon: L.divIcon({ className: 'aircraft-icon', html: el, iconSize: [24, 24], iconAnchor: [12, 12] }),
      interactive: false,
      keyboard: false,
      zIndexOffset: 1000,
    });
    const track = L.polyline([], { color: colour, weight: 2.5, opacity: 0.95, interactive: false, className: 'track' });
    const plan = L.polyline([], { color: colour, weight: 2, dashArray: '6 6', opacity: 0.9, interactive: false, className: 'plan' });
    a = { colour, el, marker, track, plan, placed: false };
    this.aircraft.set(name, a);
    track.addTo(this.layers.tracks);
    plan.addTo(this.layers.plans);
    return a;
  }

  /**
   * Draws one aircraft: its pose and status, its flown track (points [[x, y], ...]) and, when
   * following the search live, its planned path.
   */
  setAircraft({ name, x, y, heading, status, track, planned }) {
    const a = this.#aircraftEntry(name);
    a.marker.setLatLng(ll(x, y));
    if (!a.placed) {
      a.marker.addTo(this.layers.aircraft);
      a.placed = true;
    }
    const arrow = a.el.querySelector('.aircraft-arrow');
    arrow.style.transform = `rotate(${(-(heading ?? 0) * 180) / Math.PI}deg)`; // heading: CCW from east
    a.el.dataset.status = status ?? '';
    a.el.classList.toggle('inactive', status === 'removed' || status === 'ended' || status === 'home');
    a.el.querySelector('.aircraft-label').textContent = status ? `${name} · ${status}` : name;
    a.track.setLatLngs(ring(track ?? []));
    a.plan.setLatLngs(ring(planned ?? []));
  }

  // ---- operator inputs ----

  /** Redraws every input that has a position: sightings, datums, contacts, areas searched. */
  setInputs(records) {
    this.layers.inputs.eachLayer((layer) => {
      if (layer.options.className?.startsWith('input')) this.layers.inputs.removeLayer(layer);
    });
    for (const rec of records) {
      for (const layer of this.#inputLayers(rec)) layer.addTo(this.layers.inputs);
    }
  }

  #inputLayers(rec) {
    const pos = (p) => this.opts.positionOf(p);
    const fields = inputFields(rec);
    const style = INPUT_STYLE[rec.kind] ?? INPUT_STYLE.default;
    const tip = inputTooltip(rec, fields);
    const cls = `input input-${rec.kind} input-${rec.status ?? 'taken'}`;
    const out = [];
    const shape = fields.prior ?? fields.contact ?? fields.area;
    if (Array.isArray(rec.outline) && rec.outline.length >= 3) {
      // The server's own outline of an area (in metres, whatever the input was written in).
      out.push(L.polygon(nested(rec.outline), { ...style, fillOpacity: Math.min(style.fillOpacity ?? 0.2, 0.15), className: cls }));
    } else if (typeof rec.x === 'number' && typeof rec.y === 'number') {
      // The server's position of it (the mean of its distribution), with its spread when known.
      out.push(L.circleMarker(ll(rec.x, rec.y), { radius: 7, ...style, className: cls }));
      const r = shape ? spreadOf(shape) : 0;
      if (r > 0) out.push(L.circle(ll(rec.x, rec.y), { ...style, radius: r, fillOpacity: 0.08, className: cls }));
    } else if (shape) {
      for (const layer of shapeLayers(shape, pos, { ...style, className: cls })) out.push(layer);
    } else if (rec.kind === 'add_vehicle' && fields.vehicle?.start) {
      const st = fields.vehicle.start;
      const p = st.latitude !== undefined ? pos(st) : [st.x ?? -900, st.y ?? -900];
      if (p) out.push(L.circleMarker(ll(p[0], p[1]), { ...style, radius: 6, className: cls }));
    }
    for (const layer of out) layer.bindTooltip(tip);
    return out;
  }

  // ---- picking positions and areas on the map ----

  /**
   * Starts a pick: mode 'point' (one click), 'rectangle' (two corners) or 'polygon' (clicks add
   * vertices, Enter or a click on the first vertex closes it). Escape cancels. `done` gets the
   * point [x, y], the corners [[x_min, y_min], [x_max, y_max]] or the vertices.
   */
  pick(mode, prompt, done) {
    this.cancelPick();
    this.pickState = { mode, done, points: [] };
    this.map.getContainer().classList.add('picking');
    const keys = mode === 'polygon' ? ' Enter closes the polygon.' : '';
    this.#banner(`${prompt}${keys} Esc cancels.`);
  }

  cancelPick() {
    if (!this.pickState) return;
    this.pickState = null;
    this.map.getContainer().classList.remove('picking');
    this.layers.draft.clearLayers();
    this.#banner(null);
  }

  /** Shows a shape being prepared in a form (before it is sent). */
  showDraft(shape) {
    this.layers.draft.clearLayers();
    if (!shape) return;
    for (const layer of shapeLayers(shape, (p) => this.opts.positionOf(p), {
      color: '#00e5ff', weight: 2, dashArray: '4 3', fillOpacity: 0.1, className: 'draft',
    })) layer.addTo(this.layers.draft);
  }

  #banner(text) {
    if (!this.banner) return;
    this.banner.hidden = !text;
    this.banner.textContent = text ?? '';
  }

  #pickClick(x, y) {
    const s = this.pickState;
    if (!s) return;
    if (s.mode === 'point') {
      this.#finish([x, y]);
      return;
    }
    s.points.push([x, y]);
    if (s.mode === 'rectangle' && s.points.length === 2) {
      const [[x0, y0], [x1, y1]] = s.points;
      this.#finish([[Math.min(x0, x1), Math.min(y0, y1)], [Math.max(x0, x1), Math.max(y0, y1)]]);
      return;
    }
    if (s.mode === 'polygon' && s.points.length > 3) {
      // A click close to the first vertex (10 px) closes the polygon.
      const first = this.map.latLngToContainerPoint(ll(...s.points[0]));
      const last = this.map.latLngToContainerPoint(ll(x, y));
      if (first.distanceTo(last) < 10) {
        s.points.pop();
        this.#finish(s.points);
        return;
      }
    }
    this.#pickMove(x, y);
  }

  #pickMove(x, y) {
    const s = this.pickState;
    if (!s || s.mode === 'point' || !s.points.length) return;
    this.layers.draft.clearLayers();
    const style = { color: '#00e5ff', weight: 2, dashArray: '4 3', fillOpacity: 0.1, interactive: false };
    if (s.mode === 'rectangle') {
      L.rectangle(L.latLngBounds(ll(...s.points[0]), ll(x, y)), style).addTo(this.layers.draft);
    } else {
      L.polygon(ring([...s.points, [x, y]]), style).addTo(this.layers.draft);
    }
  }

  #pickKey(e) {
    const s = this.pickState;
    if (!s) return;
    if (e.key === 'Escape') {
      e.preventDefault();
      this.cancelPick();
    } else if (e.key === 'Enter' && s.mode === 'polygon' && s.points.length >= 3) {
      e.preventDefault();
      this.#finish(s.points);
    }
  }

  #finish(result) {
    const { done } = this.pickState;
    this.cancelPick();
    done(result);
  }
}

const INPUT_STYLE = {
  sighting: { color: '#00e5ff', weight: 2, fillColor: '#00e5ff', fillOpacity: 0.25, radius: 7 },
  datum: { color: '#000', weight: 2, fillColor: '#ffeb3b', fillOpacity: 0.8, radius: 7 },
  area_searched: { color: '#2ca02c', weight: 2, fillColor: '#2ca02c', fillOpacity: 0.15, dashArray: '5 3' },
  detection: { color: '#ff1744', weight: 3, fillColor: '#ff1744', fillOpacity: 0.6, radius: 8 },
  false_alarm: { color: '#9e9e9e', weight: 2, fillColor: '#9e9e9e', fillOpacity: 0.5, radius: 7 },
  add_vehicle: { color: '#333', weight: 2, fillColor: '#fff', fillOpacity: 1 },
  default: { color: '#333', weight: 2, fillOpacity: 0.3, radius: 6 },
};

/** The layers of a prior/contact/area written in the scenario's prior grammar. */
/** The input's own fields: nested under `input` in the server's records, or beside `kind`. */
export function inputFields(rec) {
  return rec.input && typeof rec.input === 'object' ? rec.input : rec;
}

/** The radius drawn about a point prior or contact [m]: σ of a Gaussian, E of a datum point. */
function spreadOf(shape) {
  switch (shape.type ?? 'gaussian') {
    case 'gaussian':
      return shape.sigma ?? (shape.covariance ? Math.sqrt(shape.covariance[0][0]) : 500);
    case 'datum_point':
      return shape.error ?? (shape.error_nm ? shape.error_nm * 1852 : 0);
    default:
      return 0;
  }
}

function shapeLayers(shape, pos, style) {
  const layers = [];
  // Areas (a rectangle, a polygon) are washed, not painted, so the map shows through.
  const area = { ...style, fillOpacity: Math.min(style.fillOpacity ?? 0.2, 0.15) };
  const point = (p) => {
    const xy = pos(p);
    if (xy) layers.push(L.circleMarker(ll(xy[0], xy[1]), { radius: 7, ...style }));
    return xy;
  };
  const circle = (p, r) => {
    const xy = pos(p);
    if (xy && r > 0) layers.push(L.circle(ll(xy[0], xy[1]), { ...style, radius: r, fillOpacity: 0.08 }));
  };
  switch (shape.type ?? 'gaussian') {
    case 'gaussian':
      point(shape.mean ?? [0, 0]);
      circle(shape.mean ?? [0, 0], shape.sigma ?? (shape.covariance ? Math.sqrt(shape.covariance[0][0]) : 500));
      break;
    case 'datum_point': {
      point(shape.position);
      const e = shape.error ?? (shape.error_nm ? shape.error_nm * 1852 : 0);
      circle(shape.position, e);
      break;
    }
    case 'mixture':
      for (const c of shape.components ?? []) point(c.mean ?? [0, 0]);
      break;
    case 'rectangle': {
      const [x0, y0] = shape.min ?? [-500, -500];
      const [x1, y1] = shape.max ?? [500, 500];
      layers.push(L.rectangle(L.latLngBounds(ll(x0, y0), ll(x1, y1)), area));
      break;
    }
    case 'polygon': {
      const pts = (shape.vertices ?? []).map(pos).filter(Boolean);
      if (pts.length >= 3) layers.push(L.polygon(ring(pts), area));
      break;
    }
    case 'datum_line': {
      const pts = (shape.waypoints ?? []).map(pos).filter(Boolean);
      if (pts.length >= 2) layers.push(L.polyline(ring(pts), { ...style, fill: false }));
      break;
    }
    default:
      break;
  }
  return layers;
}

const KIND_NAMES = {
  sighting: 'Sighting', datum: 'Datum', area_searched: 'Area searched', detection: 'Detection',
  false_alarm: 'False alarm', add_vehicle: 'Aircraft added',
};

function inputTooltip(rec, f) {
  const lines = [`<strong>${escapeHtml(KIND_NAMES[rec.kind] ?? rec.kind)}</strong> #${rec.id ?? '?'}`];
  if (rec.apply_at_step !== undefined) lines.push(`${rec.status === 'applied' ? 'applied' : 'applies'} at step ${rec.apply_at_step}`);
  if (f.weight !== undefined) lines.push(`weight ${f.weight}`);
  if (f.pod !== undefined) lines.push(`POD ${f.pod}`);
  if (f.unit) lines.push(`unit ${escapeHtml(f.unit)}`);
  if (f.vehicle?.name) lines.push(escapeHtml(f.vehicle.name));
  if (rec.outcome) lines.push(escapeHtml(rec.outcome));
  return lines.join('<br>');
}

function zoneBand(zone) {
  const f = zone.floor;
  const c = zone.ceiling;
  if (f == null && c == null) return '';
  return `${f ?? '…'}–${c ?? '…'} m`;
}

export function fmtM(v) {
  return `${(Math.round(v) || 0).toLocaleString('en-GB')} m`; // no "-0 m"
}

export function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]);
}
