// A map of sweeps in the Speed sweep view: the optional varied parameter (a field of the form
// and its values in the field's own unit, `sweep.vary` in the link as `PATH=VALUES`), and the
// map's results: the depot chart (permissible speed against the varied value, the rules in
// service as reference lines), a heat map of each quantity over speed and the value, the
// tables, and map.csv / map.json as the core writes them. The fields, the checks, the plan,
// the assembly, the comparisons with the rules and the charts are all Rust's; this module
// builds the elements and passes messages.
import { mapVaryFields, mapCharts, drawMapChart, mapChartSvg } from './pkg/railvib.js';
import { el, fmt, download, exportButtons, redrawOnResize } from './ui.js';
import { MSG, messageOf } from './protocol.js';

/** A map job (a sweep job on its point's parameters) for the pool (pool.js `request`). */
export const mapRequest = (plan) => (client, job, onFraction) =>
  client.request(MSG.SWEEP_JOB, { params: plan.points[job.point].params, job: job.job }, onFraction);

/**
 * The varied parameter's input: a choice of the form's fields (the core's `mapVaryFields`
 * for the form's parameters) and the values. `field` is the core's description (label,
 * help, key). Returns {box, text(), set(text) -> null | reason, mark(message | null),
 * refresh()}.
 */
export function createVaryField(field, readParams, onInput) {
  const select = el('select', { id: 'sweep-vary-path', name: `${field.key}.path`, 'aria-describedby': 'sweep-vary-err sweep-vary-help' });
  const values = el('input', { id: 'sweep-vary-values', name: `${field.key}.values`, type: 'text', spellcheck: 'false', autocomplete: 'off',
    placeholder: 'start:stop:step or a,b,c', 'aria-describedby': 'sweep-vary-err sweep-vary-help sweep-vary-allowed', disabled: true });
  const allowed = el('p', { class: 'help', id: 'sweep-vary-allowed', 'aria-live': 'polite' });
  const error = el('p', { class: 'error', id: 'sweep-vary-err', hidden: true });
  const help = el('p', { class: 'help', id: 'sweep-vary-help' }, `${field.help} `,
    el('span', { class: 'meta', text: `The link carries it as ${field.key}=PATH=VALUES; ${field.source}.` }));
  const box = el('fieldset', { class: 'field vary', 'data-key': field.key },
    el('legend', { text: field.label }),
    el('div', { class: 'sweep-grid' },
      el('label', { for: 'sweep-vary-path' }, 'Parameter', select),
      el('label', { for: 'sweep-vary-values' }, 'Values ', el('span', { class: 'unit', id: 'sweep-vary-unit' }), values)),
    allowed, error, help);
  let fields = [];

  function refresh() {
    const keep = select.value;
    try {
      fields = mapVaryFields(readParams());
    } catch {
      return; // the form does not read as a tree yet; the old choice stays
    }
    const groups = new Map();
    for (const f of fields) {
      if (!groups.has(f.group)) groups.set(f.group, el('optgroup', { label: f.group }));
      groups.get(f.group).append(el('option', { value: f.path, text: f.unit ? `${f.label} (${f.unit})` : f.label }));
    }
    select.replaceChildren(el('option', { value: '', text: 'none: one sweep' }), ...groups.values());
    select.value = fields.some((f) => f.path === keep) ? keep : '';
    describe();
  }

  function describe() {
    const f = fields.find((x) => x.path === select.value);
    values.disabled = !f;
    box.querySelector('#sweep-vary-unit').textContent = f?.unit ? `(${f.unit})` : '';
    allowed.textContent = f ? `${f.label}: ${f.allowed}; in the form now ${f.current}.` : '';
    allowed.hidden = !f;
  }

  select.addEventListener('focus', refresh);
  select.addEventListener('change', () => { describe(); onInput(); });
  values.addEventListener('input', onInput);
  refresh();

  return {
    box,
    /** `PATH=VALUES`, or '' for a single sweep. */
    text: () => (select.value ? `${select.value}=${values.value.trim()}` : ''),
    /** Sets the choice from `PATH=VALUES`; returns why it cannot, or null. */
    set(text) {
      refresh();
      const eq = text.indexOf('=');
      const path = eq < 0 ? text : text.slice(0, eq);
      if (text.trim() === '') {
        select.value = '';
        values.value = '';
      } else if (!fields.some((f) => f.path === path)) {
        select.value = '';
        values.value = '';
        describe();
        return `not a field a map can vary here (${path})`;
      } else {
        select.value = path;
        values.value = eq < 0 ? '' : text.slice(eq + 1);
      }
      describe();
      return null;
    },
    mark(message) {
      box.classList.toggle('invalid', Boolean(message));
      if (message) values.setAttribute('aria-invalid', 'true'); else values.removeAttribute('aria-invalid');
      error.hidden = !message;
      error.textContent = message ?? '';
    },
    refresh,
    inputs: [select, values],
  };
}

const KIND_TEXT = {
  normal: 'no restriction',
  action: 'action (no speed)',
  do_not_move: 'do not move',
  unstated: 'another document',
};

/**
 * The map's results in `container`: {show(out), hide(), redraw()}. `out` is mapAssemble's
 * {result, json, csv}. `deps`: {showProblem(text, kind), limitLabel(kind), limitValue(kind, v)}.
 */
export function createMapView(container, deps) {
  const heading = el('h3', { id: 'map-title' });
  const verdict = el('p', { class: 'verdict', id: 'map-verdict' });
  const downloads = el('div', { class: 'buttons downloads' }, el('span', { text: 'Download' }),
    el('button', { type: 'button', id: 'map-download-csv', text: 'map.csv' }),
    el('button', { type: 'button', id: 'map-download-json', text: 'map.json' }));
  const summaryNote = el('p', { class: 'note sweep-table-note', id: 'map-summary-note' });
  const summaryBox = el('div', { class: 'result-tables sweep-table', tabindex: '0', role: 'region', 'aria-labelledby': 'map-summary-note' });
  const figures = el('div', { class: 'result-charts sweep-charts map-charts' });
  const rulesNote = el('p', { class: 'note sweep-table-note', id: 'map-rules-note', text: 'The rules in service drawn on the depot chart (numbered as there) and on the force map: each with its document, how it was read and what it assumes. A grade A rule was read on the regulator\'s own page, B in a verbatim copy published elsewhere, C in a secondary source that names it. The force thresholds are wheel impact load detector readings (filtered, over an instrumented zone), the model\'s peak is the unfiltered contact force: the comparison is indicative.' });
  const rulesBox = el('div', { class: 'result-tables sweep-table', tabindex: '0', role: 'region', 'aria-labelledby': 'map-rules-note' });
  const rowsBox = el('div', { class: 'result-tables sweep-table', tabindex: '0', role: 'region', 'aria-label': 'Every run of the map' });
  const rowsDetails = el('details', { class: 'map-rows' }, el('summary', { id: 'map-rows-summary' }), rowsBox);
  const results = el('div', { id: 'map-results', hidden: true }, heading, verdict, downloads, summaryNote, summaryBox, figures, rulesNote, rulesBox, rowsDetails);
  container.append(results);
  let last = null;

  container.querySelector('#map-download-csv').addEventListener('click', () => last && download(new Blob([last.csv], { type: 'text/csv' }), 'map.csv'));
  container.querySelector('#map-download-json').addEventListener('click', () => last && download(new Blob([last.json], { type: 'application/json' }), 'map.json'));

  const axisOf = (r) => r.axes[0];
  const shown = (axis, v) => (typeof v === 'number' ? fmt(v * axis.display_scale, 6) : v);
  const axisHead = (axis) => (axis.display_unit ? `${axis.label} (${axis.display_unit})` : axis.label);
  const sizeRules = (r) => r.rules.filter((x) => x.axis === axisOf(r).path);

  function showSummary(r) {
    const axis = axisOf(r);
    const rules = sizeRules(r);
    const flatIndex = /^flats\.(\d+)\./.exec(axis.path)?.[1];
    const other = axis.path.endsWith('.length_m') ? 'depth_m' : axis.path.endsWith('.depth_m') ? 'length_m' : null;
    const cols = [axisHead(axis), 'Permissible speed (km/h)', 'Binding limit'];
    if (flatIndex != null && other) cols.splice(1, 0, `${other === 'depth_m' ? 'Depth' : 'Length'} used (mm)`);
    const head = el('tr', {}, ...cols.map((h) => el('th', { scope: 'col', text: h })),
      ...rules.map((x, k) => el('th', { scope: 'col', title: x.label, text: `${k + 1} [${x.confidence}]` })));
    const body = r.points.map((pt) => {
      const flat = flatIndex != null ? pt.flats.find((f) => f.index === Number(flatIndex)) : null;
      const bind = pt.binding_limit == null ? 'none binds (a lower bound)'
        : `${deps.limitLabel(pt.binding_limit)} at ${pt.first_failing_speed_km_per_h} km/h${pt.exceedances_at_first_failing.filter((e) => e.limit === pt.binding_limit).map((e) => ` (${deps.limitValue(e.limit, e.value)} > ${deps.limitValue(e.limit, e.limit_value)})`).join('')}`;
      const cells = [el('th', { scope: 'row', text: shown(axis, pt.values[0]) })];
      if (flat && other) cells.push(el('td', { text: fmt(flat[other] * 1e3, 4) }));
      cells.push(el('td', { class: 'speed', text: pt.permissible_speed_km_per_h == null ? 'none' : String(pt.permissible_speed_km_per_h) }));
      cells.push(el('td', { text: bind }));
      for (const rule of rules) {
        const c = r.rule_comparisons.find((x) => x.rule === rule.id && x.point === pt.index);
        const text = !c || c.kind == null ? '–' : c.kind === 'speed_limit' ? `≤ ${fmt(c.rule_speed_km_per_h, 3)} km/h` : KIND_TEXT[c.kind] ?? c.kind;
        cells.push(el('td', { text, title: c?.rule_action ?? '' }));
      }
      return el('tr', { 'data-point': pt.index }, ...cells);
    });
    summaryNote.textContent = `Per value of ${axis.label.toLowerCase()}: railvib's permissible speed (the highest swept speed at which every limit holds there and below) and the limit that binds first; then what each rule in service asks at that size (hover a cell for the rule's words; the rules are listed below the charts).${axis.derived ? ` The other size is derived: ${axis.derived.rule}.` : ''}`;
    summaryBox.replaceChildren(el('table', { class: 'summary sweep-rows map-summary', id: 'map-summary' },
      el('caption', { class: 'visually-hidden', text: 'Permissible speed per value' }),
      el('thead', {}, head), el('tbody', {}, ...body)));
  }

  function showRules(r) {
    const rules = [...sizeRules(r), ...r.rules.filter((x) => x.axis === 'peak_force_n')];
    const head = el('tr', {}, ...['No.', 'Rule', 'Confidence', 'Source', 'Assumes', 'On the chart'].map((h) => el('th', { scope: 'col', text: h })));
    const size = sizeRules(r).length;
    const body = rules.map((x, k) => el('tr', { 'data-rule': x.id },
      el('th', { scope: 'row', text: k < size ? String(k + 1) : 'force' }),
      el('td', { text: `${x.label} (${x.jurisdiction}; ${x.vehicles})` }),
      el('td', { text: `${x.confidence}: ${x.confidence_note}` }),
      el('td', {}, x.document, ' ', x.url ? el('a', { href: x.url, rel: 'noopener', target: '_blank', text: '(read at)' }) : null),
      el('td', { text: x.assumes }),
      el('td', { text: x.conversion })));
    rulesBox.replaceChildren(el('table', { class: 'summary map-rules', id: 'map-rules' },
      el('caption', { class: 'visually-hidden', text: 'Rules in service' }),
      el('thead', {}, head), el('tbody', {}, ...body)));
  }

  function showRows(r) {
    const axis = axisOf(r);
    const head = el('tr', {}, ...[axisHead(axis), 'Speed (km/h)', 'Within limits', 'Peak force (kN)', 'Dynamic factor', 'Contact lost (ms)', 'Sperling Wz']
      .map((h) => el('th', { scope: 'col', text: h })));
    const body = [];
    let n = 0;
    for (const pt of r.points) {
      pt.rows.forEach((row, k) => {
        const check = pt.checks[k];
        const failing = new Set(check.exceedances.map((e) => e.limit));
        const cell = (v, kind) => el('td', { text: v, class: kind && failing.has(kind) ? 'exceeds' : null });
        body.push(el('tr', { class: check.within_limits ? null : 'fails' },
          el('th', { scope: 'row', text: shown(axis, pt.values[0]) }),
          el('td', { text: String(row.speed_km_per_h) }),
          el('td', { text: check.within_limits ? 'yes' : `no: ${[...failing].map(deps.limitLabel).join(', ')}` }),
          cell(fmt(row.max.peak_force_n / 1e3), 'wheel_rail_force'),
          cell(fmt(row.max.dynamic_factor, 3), 'dynamic_factor'),
          cell(fmt(row.max.contact_loss_s * 1e3, 3), 'contact_loss_time'),
          cell(row.max.body_sperling_z == null ? '–' : fmt(row.max.body_sperling_z, 3), 'sperling')));
        n++;
      });
    }
    container.querySelector('#map-rows-summary').textContent = `Every run of the map (${n}), maximum over the seeds`;
    rowsBox.replaceChildren(el('table', { class: 'summary sweep-rows', id: 'map-rows' },
      el('caption', { class: 'visually-hidden', text: 'Every run of the map' }),
      el('thead', {}, head), el('tbody', {}, ...body)));
  }

  const charts = mapCharts();
  const canvases = new Map();
  function buildCharts() {
    figures.replaceChildren();
    for (const c of charts) {
      const canvas = el('canvas', { id: `map-chart-${c.id}`, role: 'img', 'aria-label': c.title });
      const exports = exportButtons(canvas, `map-${c.id}`, (w, h) => mapChartSvg(w, h, last.result, c.id),
        (text) => deps.showProblem(`${c.title}: ${text}`, 'sweep'));
      const note = c.id === 'depot'
        ? 'Blue: railvib\'s permissible speed, each point coloured by the limit that binds first (named along the line); numbered dashed lines: the rules in service (vertical where a rule\'s band begins, horizontal at a speed it allows), listed below.'
        : 'Red: the limit\'s contour (above it towards higher speeds); circles: the permissible speed at each value.';
      figures.append(el('figure', { class: 'chart', 'data-chart': `map-${c.id}` }, canvas,
        el('div', { class: 'chart-tools' }, el('span', { class: 'note', text: note }), exports)));
      canvases.set(c.id, canvas);
    }
  }
  buildCharts();

  function drawCharts() {
    if (!last || results.hidden || container.hidden) return;
    for (const c of charts) {
      const canvas = canvases.get(c.id);
      try {
        drawMapChart(canvas, last.result, c.id);
        canvas.dataset.drawn = 'true';
      } catch (err) {
        deps.showProblem(`${c.title}: ${messageOf(err)}`, 'sweep');
      }
    }
  }
  const redraw = redrawOnResize(figures, drawCharts);

  return {
    show(out) {
      last = out;
      const r = out.result;
      const axis = axisOf(r);
      results.hidden = false;
      heading.textContent = `Depot chart: permissible speed against ${axis.label.toLowerCase()}`;
      const speeds = r.points.map((p) => p.permissible_speed_km_per_h);
      verdict.textContent = `${r.points.length} values of ${axis.path}, each swept at ${r.spec.speeds_km_per_h.length} speed${r.spec.speeds_km_per_h.length === 1 ? '' : 's'}: the permissible speed runs from ${speeds[0] ?? 'none'} to ${speeds.at(-1) ?? 'none'} km/h.`;
      showSummary(r);
      showRules(r);
      showRows(r);
      drawCharts();
    },
    hide() { results.hidden = true; },
    redraw,
    get last() { return last; },
  };
}
