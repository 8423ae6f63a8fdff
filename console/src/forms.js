// The coordinator's inputs: one form per kind of POST /api/inputs (docs/console-api.md, the
// table under "Sending"). Positions are typed in metres of the local frame (x east, y north) or
// picked on the map; the server checks every field and its refusal is shown beside the form.

/** Builds an element: h('input', {id: 'x', type: 'number'}, ...children). */
function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'dataset') Object.assign(el.dataset, v);
    else if (k in el && typeof v !== 'string') el[k] = v;
    else el.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c != null) el.append(c);
  return el;
}

class FormError extends Error {
  constructor(message, input) {
    super(message);
    this.input = input;
  }
}

/** A labelled input; returns [wrapper, input]. */
function field(id, label, attrs = {}, hint) {
  const input = h(attrs.tag ?? 'input', { id, name: id, ...attrs, tag: undefined });
  const hintEl = hint ? h('span', { class: 'hint', id: `${id}-hint` }, hint) : null;
  if (hintEl) input.setAttribute('aria-describedby', hintEl.id);
  return [h('div', { class: 'field' }, h('label', { for: id }, label), input, hintEl), input];
}

function numberField(id, label, attrs = {}, hint) {
  return field(id, label, { type: 'number', step: 'any', inputmode: 'decimal', ...attrs }, hint);
}

function readNumber(input, label, { optional = false } = {}) {
  const text = input.value.trim();
  if (text === '') {
    if (optional) return undefined;
    throw new FormError(`${label}: a number is needed`, input);
  }
  const v = Number(text);
  if (!Number.isFinite(v)) throw new FormError(`${label}: not a number (${text})`, input);
  return v;
}

/** "x, y" pairs, one a line (or separated by ';'), to [[x, y], ...]. */
export function parseVertices(text) {
  return text
    .split(/[\n;]+/)
    .map((s) => s.trim())
    .filter(Boolean)
    .map((s, k) => {
      const parts = s.split(/[\s,]+/).filter(Boolean).map(Number);
      if (parts.length !== 2 || !parts.every(Number.isFinite)) {
        throw new FormError(`vertex ${k + 1}: write it as "x, y" in metres (got "${s}")`);
      }
      return parts;
    });
}

const round = (v) => Math.round(v);

const TYPE_NAMES = {
  gaussian: 'Gaussian (mean, σ)',
  datum_point: 'Datum point (position, probable error)',
  rectangle: 'Rectangle',
  polygon: 'Polygon',
};

/**
 * A shape in the scenario's prior grammar (a prior, a contact or an area): its type and the
 * fields of that type, with a "pick on map" button whose gesture follows the type.
 */
function shapeEditor(prefix, key, types, { picker, onChange }) {
  const typeSelect = h('select', { id: `${prefix}-type`, name: `${prefix}-type` },
    types.map((t) => h('option', { value: t }, TYPE_NAMES[t])));
  const [xRow, x] = numberField(`${prefix}-x`, 'x (east) [m]', { required: true, dataset: { field: key } });
  const [yRow, y] = numberField(`${prefix}-y`, 'y (north) [m]', { required: true, dataset: { field: key } });
  const [sigmaRow, sigma] = numberField(`${prefix}-sigma`, 'σ [m]', { value: '500', min: '0', required: true, dataset: { field: `${key}.sigma` } });
  const [errorRow, error] = numberField(`${prefix}-probable-error`, 'Probable error E [m]', { value: '926', min: '0', required: true, dataset: { field: `${key}.error` } },
    'the 50 % radius (0.5 NM = 926 m)');
  const [x0Row, x0] = numberField(`${prefix}-xmin`, 'x min [m]', { required: true, dataset: { field: `${key}.min` } });
  const [y0Row, y0] = numberField(`${prefix}-ymin`, 'y min [m]', { required: true, dataset: { field: `${key}.min` } });
  const [x1Row, x1] = numberField(`${prefix}-xmax`, 'x max [m]', { required: true, dataset: { field: `${key}.max` } });
  const [y1Row, y1] = numberField(`${prefix}-ymax`, 'y max [m]', { required: true, dataset: { field: `${key}.max` } });
  const [vRow, vertices] = field(`${prefix}-vertices`, 'Vertices [m]',
    { tag: 'textarea', rows: '4', required: true, spellcheck: 'false', dataset: { field: `${key}.vertices` } },
    'one "x, y" a line, at least 3');
  const pickButton = h('button', { type: 'button', id: `${prefix}-pick`, class: 'pick', 'data-testid': `${prefix}-pick` }, 'Pick on map');

  const groups = {
    point: h('fieldset', { class: 'group' }, h('legend', {}, 'Position'), h('div', { class: 'row' }, xRow, yRow)),
    sigma: h('div', { class: 'group-plain' }, sigmaRow),
    error: h('div', { class: 'group-plain' }, errorRow),
    rectangle: h('fieldset', { class: 'group' }, h('legend', {}, 'Rectangle'),
      h('div', { class: 'row' }, x0Row, y0Row), h('div', { class: 'row' }, x1Row, y1Row)),
    polygon: h('fieldset', { class: 'group' }, h('legend', {}, 'Polygon'), vRow),
  };
  const shows = {
    gaussian: ['point', 'sigma'],
    datum_point: ['point', 'error'],
    rectangle: ['rectangle'],
    polygon: ['polygon'],
  };
  const update = () => {
    const on = new Set(shows[typeSelect.value]);
    for (const [name, g] of Object.entries(groups)) {
      g.hidden = !on.has(name);
      for (const el of g.querySelectorAll('input, textarea')) el.disabled = g.hidden;
    }
    const t = typeSelect.value;
    pickButton.textContent = t === 'rectangle' ? 'Draw rectangle on map'
      : t === 'polygon' ? 'Draw polygon on map' : 'Pick on map';
  };
  typeSelect.addEventListener('change', () => { update(); onChange(); });

  pickButton.addEventListener('click', () => {
    const t = typeSelect.value;
    if (t === 'rectangle') {
      picker.pick('rectangle', 'Click two opposite corners of the rectangle.', ([[a, b], [c, d]]) => {
        x0.value = round(a); y0.value = round(b); x1.value = round(c); y1.value = round(d);
        onChange();
        x0.focus();
      });
    } else if (t === 'polygon') {
      picker.pick('polygon', 'Click the polygon\'s vertices.', (pts) => {
        vertices.value = pts.map(([a, b]) => `${round(a)}, ${round(b)}`).join('\n');
        onChange();
        vertices.focus();
      });
    } else {
      picker.pick('point', 'Click the position on the map.', ([a, b]) => {
        x.value = round(a); y.value = round(b);
        onChange();
        x.focus();
      });
    }
  });

  const collect = () => {
    const t = typeSelect.value;
    if (t === 'gaussian') {
      return { type: t, mean: [readNumber(x, 'x'), readNumber(y, 'y')], sigma: readNumber(sigma, 'σ') };
    }
    if (t === 'datum_point') {
      return { type: t, position: [readNumber(x, 'x'), readNumber(y, 'y')], error: readNumber(error, 'E') };
    }
    if (t === 'rectangle') {
      return {
        type: t,
        min: [readNumber(x0, 'x min'), readNumber(y0, 'y min')],
        max: [readNumber(x1, 'x max'), readNumber(y1, 'y max')],
      };
    }
    const vs = parseVertices(vertices.value);
    if (vs.length < 3) throw new FormError('a polygon needs at least 3 vertices', vertices);
    return { type: t, vertices: vs };
  };

  const el = h('div', { class: 'shape' },
    types.length > 1 ? h('div', { class: 'field' }, h('label', { for: typeSelect.id }, 'Shape'), typeSelect) : null,
    Object.values(groups), pickButton);
  if (types.length === 1) typeSelect.value = types[0];
  update();
  el.addEventListener('input', onChange);
  return { el, collect };
}

/** The optional "applies at" time shared by every form. */
function timeField(kind) {
  const [row, input] = field(`${kind}-time`, 'Applies at', { type: 'text', placeholder: 'now', autocomplete: 'off', dataset: { field: 'time' } },
    'blank: now; or mission seconds, or UTC (2016-01-14T01:00:00Z)');
  const collect = () => {
    const text = input.value.trim();
    if (!text) return undefined;
    const v = Number(text);
    return Number.isFinite(v) ? v : text;
  };
  return { el: row, collect };
}

/** The forms of every input kind, one shown at a time by the kind selector. */
export class InputForms {
  /**
   * @param {HTMLElement} container where the forms go
   * @param {HTMLSelectElement} kindSelect #input-kind
   * @param {object} deps {picker (SearchMap: pick, showDraft), send(input) -> {ok, status, body}}
   */
  constructor(container, kindSelect, deps) {
    this.deps = deps;
    this.nameSelects = [];
    this.forms = new Map();
    this.aircraft = [];
    for (const [kind, build] of Object.entries(this.#definitions())) {
      const form = this.#form(kind, build);
      container.append(form);
      this.forms.set(kind, form);
    }
    this.kindSelect = kindSelect;
    kindSelect.addEventListener('change', () => this.show(kindSelect.value));
    this.show(kindSelect.value);
  }

  show(kind) {
    this.deps.picker.cancelPick();
    this.deps.picker.showDraft(null);
    for (const [k, form] of this.forms) form.hidden = k !== kind;
    this.forms.get(kind)?.refreshDraft?.();
  }

  /** The aircraft that remove_vehicle and send_home can name. */
  setAircraft(names) {
    if (names.join('\n') === this.aircraft.join('\n')) return;
    this.aircraft = [...names];
    for (const select of this.nameSelects) {
      const keep = select.value;
      select.replaceChildren(...names.map((n) => h('option', { value: n }, n)));
      if (names.includes(keep)) select.value = keep;
    }
  }

  #definitions() {
    const shape = (kind, key, types) => shapeEditor(kind, key, types, {
      picker: this.deps.picker,
      onChange: () => this.forms.get(kind)?.refreshDraft?.(),
    });
    const nameField = (kind) => {
      const select = h('select', { id: `${kind}-name`, name: `${kind}-name`, required: true, dataset: { field: 'name' } });
      this.nameSelects.push(select);
      return { el: h('div', { class: 'field' }, h('label', { for: select.id }, 'Aircraft'), select), collect: () => select.value };
    };
    const num = (kind, name, label, attrs, hint, optional) => {
      const [row, input] = numberField(`${kind}-${name}`, label, { dataset: { field: name }, required: !optional, ...attrs }, hint);
      return { el: row, collect: () => readNumber(input, label, { optional }) };
    };
    const text = (kind, name, label, attrs, hint) => {
      const [row, input] = field(`${kind}-${name}`, label, { type: 'text', autocomplete: 'off', dataset: { field: name }, ...attrs }, hint);
      return { el: row, collect: () => input.value.trim() || undefined };
    };

    return {
      sighting: () => ({
        title: 'A sighting mixes a new prior into the belief: (1 − w) · belief + w · prior.',
        parts: {
          prior: shape('sighting', 'prior', ['gaussian', 'datum_point', 'rectangle', 'polygon']),
          weight: num('sighting', 'weight', 'Weight w', { value: '0.5', min: '0', max: '1' }, 'in (0, 1]'),
        },
        draft: 'prior',
      }),
      datum: () => ({
        title: 'A new or moved datum: the belief becomes this prior (what was searched is forgotten).',
        parts: { prior: shape('datum', 'prior', ['datum_point', 'gaussian', 'rectangle', 'polygon']) },
        draft: 'prior',
      }),
      area_searched: () => ({
        title: 'Another unit searched this area: each cell × (1 − POD × its share inside).',
        parts: {
          area: shape('area_searched', 'area', ['rectangle', 'polygon']),
          pod: num('area_searched', 'pod', 'POD', { value: '0.8', min: '0', max: '1' }, 'in (0, 1]'),
          unit: text('area_searched', 'unit', 'Unit', { placeholder: 'e.g. lifeboat' }),
        },
        draft: 'area',
      }),
      detection: () => ({
        title: 'A reported detection: the belief × the contact\'s density.',
        parts: { contact: shape('detection', 'contact', ['gaussian', 'datum_point']) },
        draft: 'contact',
      }),
      false_alarm: () => ({
        title: 'A contact that proved not to be the target: belief × (1 − POD × density / peak).',
        parts: {
          contact: shape('false_alarm', 'contact', ['gaussian', 'datum_point']),
          pod: num('false_alarm', 'pod', 'POD', { value: '0.9', min: '0', max: '1' }, 'in (0, 1]'),
        },
        draft: 'contact',
      }),
      add_vehicle: () => this.#vehicleDefinition(num, text),
      remove_vehicle: () => ({
        title: 'The aircraft leaves the search (its track stays in the record).',
        parts: { name: nameField('remove_vehicle') },
      }),
      send_home: () => ({
        title: 'The aircraft stops searching and returns to base.',
        parts: { name: nameField('send_home') },
      }),
      replan: () => ({ title: 'The team is planned again before the next step.', parts: {} }),
    };
  }

  #vehicleDefinition(num, text) {
    const k = 'add_vehicle';
    const name = text(k, 'name', 'Name', { required: true, dataset: { field: 'vehicle.name' } });
    const speed = num(k, 'speed', 'Speed [m/s]', { value: '50', min: '0', dataset: { field: 'vehicle.speed' } });
    const turn = num(k, 'max_turn_rate', 'Max turn rate [rad/s]', { value: '1.1607', min: '0', dataset: { field: 'vehicle.max_turn_rate' } });
    const altitude = num(k, 'altitude', 'Altitude [m]', { min: '0', dataset: { field: 'vehicle.altitude' } }, 'blank: its radar\'s', true);
    const x = num(k, 'x', 'Start x (east) [m]', { dataset: { field: 'vehicle.start' } });
    const y = num(k, 'y', 'Start y (north) [m]', { dataset: { field: 'vehicle.start' } });
    const heading = num(k, 'heading_deg', 'Heading [deg]', { value: '90', dataset: { field: 'vehicle.start.heading_deg' } }, 'counter-clockwise from east: 90 = north');
    const launch = text(k, 'launch_time', 'Launch time', { placeholder: 'as the server decides', dataset: { field: 'vehicle.launch_time' } },
      'mission seconds or UTC, at or after now');
    const endurance = num(k, 'endurance', 'Endurance [s]', { min: '0', dataset: { field: 'vehicle.endurance' } }, 'blank: unlimited', true);
    const pick = h('button', { type: 'button', id: `${k}-pick`, class: 'pick', 'data-testid': `${k}-pick` }, 'Pick start on map');
    pick.addEventListener('click', () => {
      this.deps.picker.pick('point', 'Click the new aircraft\'s start.', ([a, b]) => {
        document.getElementById(`${k}-x`).value = round(a);
        document.getElementById(`${k}-y`).value = round(b);
        this.forms.get(k)?.refreshDraft?.();
        document.getElementById(`${k}-x`).focus();
      });
    });
    return {
      title: 'A new aircraft joins the team (it flies the scenario\'s sensor).',
      parts: {
        name, speed, turn, altitude,
        start: { el: h('div', {}, h('div', { class: 'row' }, x.el, y.el), pick), collect: () => null },
        heading, launch, endurance,
      },
      payload: () => {
        const launchText = launch.collect();
        const launchNum = launchText === undefined ? undefined : Number(launchText);
        return {
          vehicle: {
            name: name.collect(),
            speed: speed.collect(),
            max_turn_rate: turn.collect(),
            altitude: altitude.collect(),
            start: { x: x.collect(), y: y.collect(), heading_deg: heading.collect() },
            launch_time: launchText === undefined ? undefined
              : (Number.isFinite(launchNum) ? launchNum : launchText),
            endurance: endurance.collect(),
          },
        };
      },
      draftOf: () => {
        try {
          return { type: 'datum_point', position: [x.collect(), y.collect()], error: 0 };
        } catch {
          return null;
        }
      },
    };
  }

  #form(kind, build) {
    const def = build();
    const time = timeField(kind);
    const submit = h('button', { type: 'submit', id: `${kind}-submit`, class: 'submit', 'data-testid': `${kind}-submit` }, 'Send');
    const error = h('p', { id: `${kind}-error`, class: 'form-error', role: 'alert', 'data-testid': `${kind}-error` });
    const status = h('p', { id: `${kind}-status`, class: 'form-status', role: 'status', 'data-testid': `${kind}-status` });
    const form = h('form', { id: `${kind}-form`, class: 'input-form', 'data-testid': `${kind}-form`, novalidate: true, 'aria-describedby': `${kind}-about` },
      h('p', { class: 'about', id: `${kind}-about` }, def.title),
      Object.values(def.parts).map((p) => p.el),
      time.el, submit, error, status);

    const payload = () => {
      const body = { kind };
      if (def.payload) Object.assign(body, def.payload());
      else for (const [key, part] of Object.entries(def.parts)) body[key] = part.collect();
      body.time = time.collect();
      return JSON.parse(JSON.stringify(body)); // drops the fields left blank (undefined)
    };

    form.refreshDraft = () => {
      if (form.hidden) return;
      let shape = null;
      try {
        shape = def.draftOf ? def.draftOf() : (def.draft ? def.parts[def.draft].collect() : null);
      } catch {
        shape = null;
      }
      this.deps.picker.showDraft(shape);
    };

    const clearMarks = () => {
      for (const el of form.querySelectorAll('[aria-invalid]')) el.removeAttribute('aria-invalid');
    };

    form.addEventListener('submit', async (ev) => {
      ev.preventDefault();
      clearMarks();
      error.textContent = '';
      status.textContent = '';
      let body;
      try {
        body = payload();
      } catch (err) {
        error.textContent = err.message;
        if (err.input) {
          err.input.setAttribute('aria-invalid', 'true');
          err.input.focus();
        }
        return;
      }
      submit.disabled = true;
      form.setAttribute('aria-busy', 'true');
      const res = await this.deps.send(body);
      submit.disabled = false;
      form.removeAttribute('aria-busy');
      if (res.ok) {
        const b = res.body;
        status.textContent = `Accepted as input #${b.id}: applies at step ${b.apply_at_step} (t = ${b.time} s).`;
        this.deps.picker.showDraft(null);
        return;
      }
      const text = res.body?.error ?? `HTTP ${res.status}`;
      error.textContent = res.status === 400 ? text : `${res.status}: ${text}`;
      // Mark the field the server named (its path, e.g. prior.mean or vehicle.speed).
      const path = res.body?.field;
      if (path) {
        const target = [...form.querySelectorAll('[data-field]')]
          .filter((el) => !el.disabled && (path === el.dataset.field || path.startsWith(`${el.dataset.field}.`) || path.startsWith(`${el.dataset.field}[`)))
          .sort((a, b) => b.dataset.field.length - a.dataset.field.length)[0];
        target?.setAttribute('aria-invalid', 'true');
      }
    });
    return form;
  }
}
