// The Speed sweep view: the current form parameters run at a list of speeds (and optionally
// several irregularity seeds) on a pool of module workers (pool.js), then assembled, decided
// and written by the railvib core exactly as `railvib sweep` does (sweep.json, sweep.csv).
// The settings (labels, units, defaults, sources of the limits) come from Rust
// (`sweepFields`); the charts are drawn by Rust with plotters on the main thread.
import { sweepFields, sweepCheck, sweepPlan, sweepAssemble, sweepCharts, drawSweepChart, sweepChartSvg, mapPlan, mapAssemble } from './pkg/railvib.js';
import { el, fmt, seconds, timeLeft, download, exportButtons, redrawOnResize, singleTask } from './ui.js';
import { runPool, poolSize, sweepRequest, Cancelled } from './pool.js';
import { messageOf } from './protocol.js';
import { createVaryField, createMapView, mapRequest } from './map.js';
const idOf = (name) => `sweep-${name.replaceAll('_', '-')}`;

/**
 * Builds the sweep view into `container`. `deps`: {readParams(), check() -> violations |
 * null, setStatus(text), showProblem(text, kind), clearProblems(kind), updateLink(),
 * copyLink(button), makeWorker()}. Returns {extras(), apply(extras) -> [ignored text],
 * run(), cancel(), get running}.
 */
export function createSweep(container, deps) {
  const fields = sweepFields();
  const settingList = [fields.speeds, fields.seeds, ...fields.limits, fields.vary];
  const inputs = new Map();

  function fieldBox(f) {
    const id = idOf(f.name);
    const label = el('label', { for: id }, f.label.charAt(0).toUpperCase() + f.label.slice(1));
    if (f.unit) label.append(' ', el('span', { class: 'unit', text: `(${f.unit})` }));
    const input = el('input', { id, name: f.key, type: 'text', value: f.default, spellcheck: 'false', autocomplete: 'off',
      placeholder: f.default || 'the form’s seed', 'aria-describedby': `${id}-err ${id}-help` });
    const error = el('p', { class: 'error', id: `${id}-err`, hidden: true });
    const help = el('p', { class: 'help', id: `${id}-help` }, `${f.help} `,
      el('span', { class: 'meta', text: `Default ${f.default === '' ? 'empty' : f.default}. Source: ${f.source}.` }));
    inputs.set(f.key, { f, input, error, box: null });
    const box = el('div', { class: 'field', 'data-key': f.key }, label, input, error, help);
    inputs.get(f.key).box = box;
    return box;
  }

  const runButton = el('button', { type: 'button', id: 'sweep-run', class: 'primary', text: 'Run sweep' });
  const cancelButton = el('button', { type: 'button', id: 'sweep-cancel', text: 'Cancel', disabled: true });
  const linkButton = el('button', { type: 'button', id: 'sweep-copy-link', text: 'Copy link' });
  const bar = el('progress', { id: 'sweep-progress', max: 100, value: 0, 'aria-label': 'Sweep done' });
  const barText = el('span', { id: 'sweep-progress-text', 'aria-live': 'off' });
  const progressBox = el('div', { class: 'progress', id: 'sweep-progress-box', hidden: true }, bar, barText);
  const refusal = el('p', { class: 'error', id: 'sweep-error', role: 'alert', hidden: true });
  const warning = el('p', { class: 'note', id: 'sweep-warning', hidden: true });
  const cores = poolSize(Infinity);
  let timer = 0;
  const changed = () => {
    clearTimeout(timer);
    timer = setTimeout(() => { mark(); deps.updateLink(); }, 150);
  };
  const vary = createVaryField(fields.vary, deps.readParams, changed);
  const controls = el('div', { class: 'controls sweep-controls' },
    el('p', { class: 'note', text: `Runs the parameters of the form at each speed (and seed), on a pool of up to ${cores} worker${cores === 1 ? '' : 's'} (one per core this browser reports), and finds the highest speed at which every limit holds there and at every lower speed. Each setting below names its default and where the default comes from.` }),
    el('div', { class: 'sweep-grid' }, fieldBox(fields.speeds), fieldBox(fields.seeds)),
    el('fieldset', { class: 'limits' }, el('legend', { text: 'Limits (a number, or off)' }),
      el('div', { class: 'sweep-grid' }, ...fields.limits.map(fieldBox))),
    vary.box,
    el('div', { class: 'buttons' }, runButton, cancelButton, linkButton),
    refusal, warning, progressBox);

  const verdict = el('p', { class: 'verdict', id: 'sweep-verdict' });
  const decision = el('dl', { class: 'decision', id: 'sweep-decision' });
  const downloads = el('div', { class: 'buttons downloads' }, el('span', { text: 'Download' }),
    el('button', { type: 'button', id: 'sweep-download-csv', text: 'sweep.csv' }),
    el('button', { type: 'button', id: 'sweep-download-json', text: 'sweep.json' }));
  // The table scrolls sideways inside its box; its explanation stays outside, in view.
  const tableNote = el('p', { class: 'note sweep-table-note', id: 'sweep-table-note' });
  const tableBox = el('div', { class: 'result-tables sweep-table', tabindex: '0', role: 'region', 'aria-labelledby': 'sweep-table-note' });
  const figures = el('div', { class: 'result-charts sweep-charts' });
  const results = el('div', { id: 'sweep-results', hidden: true }, verdict, decision, downloads, tableNote, tableBox, figures);
  container.append(controls, results);
  const limitLabel = (kind) => fields.limits.find((f) => f.kind === kind)?.label ?? kind;
  const limitValue = (kind, v) => {
    if (v == null) return 'not computed';
    if (kind === 'wheel_rail_force') return `${fmt(v / 1e3)} kN`;
    if (kind === 'contact_loss_time') return `${fmt(v * 1e3)} ms`;
    return fmt(v, 3);
  };
  const mapView = createMapView(container, { showProblem: deps.showProblem, limitLabel, limitValue });

  const task = singleTask(setRunning); // the pool of the sweep, if one runs
  let last = null; // {result, json, csv}
  let sweeps = 0;
  let maps = 0;

  function settings() {
    const limits = {};
    for (const f of fields.limits) limits[f.name] = inputs.get(f.key).input.value;
    return { speeds: inputs.get(fields.speeds.key).input.value, seeds: inputs.get(fields.seeds.key).input.value, limits, vary: vary.text() };
  }

  /** Marks each setting's problem at its field; returns the problems. */
  function mark() {
    const problems = sweepCheck(settings());
    for (const { input, error, box } of inputs.values()) {
      box.classList.remove('invalid');
      input.removeAttribute('aria-invalid');
      error.hidden = true;
    }
    vary.mark(problems.find((p) => p.key === fields.vary.key)?.message ?? null);
    for (const p of problems) {
      const s = inputs.get(p.key);
      if (!s) continue;
      s.box.classList.add('invalid');
      s.input.setAttribute('aria-invalid', 'true');
      s.error.hidden = false;
      s.error.textContent = p.message;
    }
    return problems;
  }
  for (const { input } of inputs.values()) {
    input.addEventListener('input', changed);
    input.addEventListener('keydown', (e) => { if (e.key === 'Enter') run(); });
  }
  for (const input of vary.inputs) input.addEventListener('keydown', (e) => { if (e.key === 'Enter') run(); });

  function setRunning(on) {
    runButton.disabled = on;
    cancelButton.disabled = !on;
    progressBox.hidden = !on;
    document.body.dataset.sweeping = String(on);
  }

  function refuse(text) {
    refusal.hidden = false;
    refusal.textContent = text;
    deps.setStatus(`Sweep refused: ${text}`);
  }

  async function run() {
    if (task.busy) return;
    refusal.hidden = true;
    deps.clearProblems('sweep');
    const violations = await deps.check();
    if (violations === null) return;
    if (violations.length) {
      refuse(`${violations.length} invalid parameter value${violations.length === 1 ? '' : 's'} (${violations.map((v) => v.path).join(', ')}), marked in the form.`);
      return;
    }
    const problems = mark();
    if (problems.length) {
      refuse(problems.map((p) => p.message).join('; '));
      return;
    }
    const params = deps.readParams();
    const isMap = vary.text() !== '';
    let plan;
    try {
      plan = isMap ? mapPlan(params, settings()) : sweepPlan(params, settings());
    } catch (err) {
      refuse(messageOf(err));
      return;
    }
    deps.updateLink();
    // The core's warnings, as `railvib sweep` prints them (e.g. seeds on an even track).
    const notes = [...plan.warnings, ...(isMap ? plan.derived.map((d) => `the varied size leads: ${d.rule}`) : [])];
    warning.hidden = notes.length === 0;
    warning.textContent = notes.map((w) => `${w.charAt(0).toUpperCase()}${w.slice(1)}.`).join(' ');
    const started = performance.now();
    const what = isMap
      ? `${plan.points.length} value${plan.points.length === 1 ? '' : 's'} × ${plan.spec.speeds_km_per_h.length} speed${plan.spec.speeds_km_per_h.length === 1 ? '' : 's'}`
      : `${plan.spec.speeds_km_per_h.length} speed${plan.spec.speeds_km_per_h.length === 1 ? '' : 's'}`;
    const pool = runPool({
      jobs: plan.jobs,
      request: isMap ? mapRequest(plan) : sweepRequest(params),
      makeWorker: deps.makeWorker,
      onProgress: ({ fraction, done, total }) => {
        const elapsed = (performance.now() - started) / 1000;
        bar.value = Math.round(fraction * 100);
        barText.textContent = `${done} of ${total} run${total === 1 ? '' : 's'} done${isMap ? ` (${what})` : ''}, ${Math.round(fraction * 100)} % of simulated time, ${seconds(elapsed)} elapsed${done < total ? timeLeft(elapsed, fraction) : ''}`;
      },
    });
    bar.value = 0;
    barText.textContent = `starting ${pool.size} worker${pool.size === 1 ? '' : 's'}…`;
    document.body.dataset.sweepWorkers = String(pool.size);
    deps.setStatus(`${isMap ? 'Mapping' : 'Sweeping'} ${what} (${plan.jobs.length} run${plan.jobs.length === 1 ? '' : 's'}) on ${pool.size} worker${pool.size === 1 ? '' : 's'}…`);
    await task.run(pool, pool.promise, (answers) => {
      const wall = (performance.now() - started) / 1000;
      if (isMap) {
        const out = mapAssemble(params, plan, answers, wall, pool.size);
        results.hidden = true;
        last = null;
        mapView.show(out);
        maps += 1;
        document.body.dataset.maps = String(maps);
        deps.setStatus(`Map complete: ${plan.jobs.length} run${plan.jobs.length === 1 ? '' : 's'} (${what}) in ${wall.toFixed(2)} s on ${pool.size} worker${pool.size === 1 ? '' : 's'}.`);
        return;
      }
      last = sweepAssemble(params, plan, answers, wall, pool.size);
      mapView.hide();
      show(last);
      sweeps += 1;
      document.body.dataset.sweeps = String(sweeps);
      deps.setStatus(`Sweep complete: ${plan.jobs.length} run${plan.jobs.length === 1 ? '' : 's'} in ${wall.toFixed(2)} s on ${pool.size} worker${pool.size === 1 ? '' : 's'}. ${last.result.verdict}`);
    }, (err) => {
      deps.setStatus(`The ${isMap ? 'map' : 'sweep'} failed.`);
      deps.showProblem(`The ${isMap ? 'map' : 'sweep'} stopped: ${messageOf(err)}`, 'sweep');
    }, (err) => err instanceof Cancelled);
  }

  function cancel() {
    const pool = task.cancel();
    if (!pool) return;
    pool.cancel();
    deps.setStatus(`${vary.text() ? 'Map' : 'Sweep'} cancelled; every worker of the pool was stopped.`);
  }

  runButton.addEventListener('click', run);
  cancelButton.addEventListener('click', cancel);
  linkButton.addEventListener('click', () => deps.copyLink(linkButton));
  container.querySelector('#sweep-download-csv').addEventListener('click', () => last && download(new Blob([last.csv], { type: 'text/csv' }), 'sweep.csv'));
  container.querySelector('#sweep-download-json').addEventListener('click', () => last && download(new Blob([last.json], { type: 'application/json' }), 'sweep.json'));

  // Results: the decision, the table of rows, the charts.

  function showDecision(r) {
    verdict.textContent = r.verdict;
    const items = [
      ['Permissible speed', r.permissible_speed_km_per_h == null ? 'none of the swept speeds' : `${r.permissible_speed_km_per_h} km/h`, 'sweep-permissible'],
      ['Binding limit', r.binding_limit == null ? 'none (every limit holds)' : `${limitLabel(r.binding_limit)} at ${r.first_failing_speed_km_per_h} km/h (${r.exceedances_at_first_failing.filter((e) => e.limit === r.binding_limit).map((e) => `${limitValue(e.limit, e.value)} > ${limitValue(e.limit, e.limit_value)}`).join('')})`, 'sweep-binding'],
      ...r.first_failing_by_limit.map((o) => [`First fails: ${limitLabel(o.limit)} ≤ ${limitValue(o.limit, o.limit_value)}`,
        o.first_failing_speed_km_per_h == null ? 'holds at every swept speed' : `${o.first_failing_speed_km_per_h} km/h`, null]),
    ];
    decision.replaceChildren(...items.flatMap(([k, v, id]) => [el('dt', { text: k }), el('dd', { text: v, id })]));
  }

  function showTable(r) {
    const several = r.rows.some((row) => row.seeds.length > 1);
    const both = (get, scale = 1, digits = 4) => (row) => {
      const mx = get(row.max); const mn = get(row.mean);
      const f = (v) => (v == null ? '–' : fmt(v * scale, digits));
      return several ? `${f(mx)} (${f(mn)})` : f(mx);
    };
    // The verdict comes right after the speed, and both stay in view while the table scrolls
    // sideways (style.css), so that no screen hides whether a speed passes.
    const cols = [
      ['Speed (km/h)', (row) => String(row.speed_km_per_h)],
      ['Within limits', null],
      ['Peak force (kN)', both((m) => m.peak_force_n, 1e-3), 'wheel_rail_force'],
      ['Dynamic factor', both((m) => m.dynamic_factor, 1, 3), 'dynamic_factor'],
      ['Contact lost (ms)', both((m) => m.contact_loss_s, 1e3, 3), 'contact_loss_time'],
      ['Losses', both((m) => m.contact_loss_events, 1, 3)],
      ...[0, 1, 2, 3].map((i) => [`Wheelset ${i + 1} (m/s²)`, both((m) => m.wheelset_accel_z_m_s2[i])]),
      ...[0, 1].map((i) => [`Bogie ${i + 1} (m/s²)`, both((m) => m.bogie_accel_z_m_s2[i])]),
      ['Body (m/s²)', both((m) => m.body_accel_z_m_s2)],
      ['Sperling Wz', both((m) => m.body_sperling_z, 1, 3), 'sperling'],
    ];
    const head = el('tr', {}, ...cols.map(([h]) => el('th', { scope: 'col', text: h })));
    const body = r.rows.map((row, k) => {
      const check = r.checks[k];
      const failing = new Set(check.exceedances.map((e) => e.limit));
      const cells = cols.map(([, get, kind], i) => {
        if (i === 0) return el('th', { scope: 'row', text: get(row) });
        if (!get) return el('td', { class: 'verdict-cell', text: check.within_limits ? 'yes' : `no: ${[...failing].map(limitLabel).join(', ')}` });
        return el('td', { text: get(row), class: kind && failing.has(kind) ? 'exceeds' : null });
      });
      return el('tr', { 'data-speed': row.speed_km_per_h, class: check.within_limits ? null : 'fails' }, ...cells);
    });
    const caption = several
      ? `Per speed, maximum over the ${r.rows[0].seeds.length} seeds (mean in brackets); the limits are checked against the maximum. Evaluated wheel${r.rows[0].wheels.length === 1 ? '' : 's'}: ${r.rows[0].wheels.join(', ')}${r.rows[0].flat_wheels ? ' (with flats)' : ' (no flats: all wheels)'}.`
      : `Per speed. Evaluated wheel${r.rows[0].wheels.length === 1 ? '' : 's'} for force, dynamic factor and contact: ${r.rows[0].wheels.join(', ')}${r.rows[0].flat_wheels ? ' (with flats)' : ' (no flats: all wheels)'}. Accelerations are peaks of |a|.`;
    tableNote.textContent = `${caption} The table scrolls sideways; the speed and its verdict stay in view.`;
    tableBox.replaceChildren(el('table', { class: 'summary sweep-rows', id: 'sweep-rows', 'aria-describedby': 'sweep-table-note' },
      el('caption', { class: 'visually-hidden', text: 'Each swept speed' }),
      el('thead', {}, head), el('tbody', {}, ...body)));
    stickVerdict();
  }

  // The verdict column sticks beside the speed column: its offset is the speed column's width.
  function stickVerdict() {
    const table = tableBox.querySelector('table');
    const first = table?.querySelector('thead th');
    if (first && first.offsetWidth) table.style.setProperty('--first-col', `${first.offsetWidth}px`);
  }

  const charts = sweepCharts();
  const canvases = new Map();
  function buildCharts() {
    figures.replaceChildren();
    for (const c of charts) {
      const canvas = el('canvas', { id: `sweep-chart-${c.id}`, role: 'img', 'aria-label': c.title });
      const exports = exportButtons(canvas, `sweep-${c.id}`, (w, h) => sweepChartSvg(w, h, last.result, c.id),
        (text) => deps.showProblem(`${c.title}: ${text}`, 'sweep'));
      figures.append(el('figure', { class: 'chart', 'data-chart': `sweep-${c.id}` }, canvas,
        el('div', { class: 'chart-tools' }, el('span', { class: 'note', text: c.limit ? `Dashed red: the ${limitLabel(c.limit)} limit (if on); red points exceed it. Dashed green: the permissible speed.` : 'Dashed green: the permissible speed.' }),
          exports)));
      canvases.set(c.id, canvas);
    }
  }
  buildCharts();

  function drawCharts() {
    if (!last || results.hidden || container.hidden) return;
    for (const c of charts) {
      const canvas = canvases.get(c.id);
      try {
        drawSweepChart(canvas, last.result, c.id);
        canvas.dataset.drawn = 'true';
      } catch (err) {
        deps.showProblem(`${c.title}: ${messageOf(err)}`, 'sweep');
      }
    }
  }

  function show(out) {
    results.hidden = false;
    showDecision(out.result);
    showTable(out.result);
    drawCharts();
    stickVerdict();
  }

  // Redraw at the new size (rotation, resize, zoom, or the view shown again).
  const redraw = redrawOnResize(figures, () => { drawCharts(); stickVerdict(); });

  return {
    /** The link keys of the settings that differ from their defaults. */
    extras() {
      const out = {};
      for (const { f, input } of inputs.values()) {
        let v = input.value.trim();
        // An empty limit is off; empty seeds are the default (the form's seed).
        if (v === '' && fields.limits.includes(f)) v = 'off';
        if (v !== f.default) out[f.key] = v;
      }
      if (vary.text()) out[fields.vary.key] = vary.text();
      return out;
    },
    /** Applies the `sweep.*` keys of a link; returns what was ignored and why. */
    apply(extras) {
      const ignored = [];
      for (const [key, value] of Object.entries(extras)) {
        if (!key.startsWith('sweep.')) continue;
        if (key === fields.vary.key) {
          const why = vary.set(value);
          // The core's reason when it has one (an unknown path is named as `railvib` names it).
          const core = why && sweepCheck({ ...settings(), vary: value }).find((p) => p.key === key);
          if (why) ignored.push(`${key}=${value} (${core ? core.message : why})`);
          continue;
        }
        const s = inputs.get(key);
        if (!s) ignored.push(`${key} (not a sweep setting; known: ${settingList.map((f) => f.key).join(', ')})`);
        else s.input.value = value;
      }
      for (const p of sweepCheck(settings())) {
        ignored.push(`${p.key}=${p.value} (${p.message})`);
        if (p.key === fields.vary.key) vary.set('');
        else inputs.get(p.key).input.value = inputs.get(p.key).f.default;
      }
      mark();
      return ignored;
    },
    /** True when `extras` carries any sweep setting. */
    has: (extras) => Object.keys(extras).some((k) => k.startsWith('sweep.')),
    run,
    cancel,
    redraw: () => { redraw(); mapView.redraw(); stickVerdict(); },
    get running() { return task.busy; },
  };
}
