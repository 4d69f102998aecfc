// The results of a run (and of a kept run "A"): time-history charts drawn by the railvib
// module with plotters on the main thread, from envelopes (min/max per pixel column) that the
// worker keeping the run computes for the chart's window and width; a cross-hair read-out,
// drag to zoom and double-click to reset on every chart, one time window for all; and the
// summary tables with A, B and B/A side by side. Nothing here computes: peaks, rms, Sperling,
// static loads, frequencies and every ratio B/A are the core's (the run's report and
// `compareRuns`), and so are the units shown (kN, mm: the run's `display_units`).
import { drawSeries, seriesSvg, sperlingBands, compareRuns, palette, wheels } from './pkg/railvib.js';
import { el, fmt, exportButtons, redrawOnResize, tableScroll } from './ui.js';
import { interact } from './interact.js';

const W = [1, 2, 3, 4];

// Read once the wasm module is initialised (module evaluation comes before init): the core's
// curve colours (Okabe–Ito) and wheel labels.
let colours = null;
export const colour = (k) => {
  colours ??= palette();
  return colours[k % colours.length];
};

let charts = null;
/** The charts of a run's channels (their channel names as the core gives them). */
export function resultCharts() {
  charts ??= chartList(wheels().map((w) => w.label));
  return charts;
}

const chartList = (wheelLabels) => [
  { id: 'wheelset-z', title: 'Wheelset vertical acceleration', label: 'Acceleration', channels: W.map((w) => `wheelset${w}.accel_z`), shown: 2 },
  { id: 'wheelset-roll', title: 'Wheelset roll acceleration', label: 'Roll acceleration', channels: W.map((w) => `wheelset${w}.accel_roll`), shown: 2 },
  { id: 'bogie-z', title: 'Bogie vertical acceleration', label: 'Acceleration', channels: ['bogie1.accel_z', 'bogie2.accel_z'], shown: 2 },
  { id: 'bogie-roll', title: 'Bogie roll acceleration', label: 'Roll acceleration', channels: ['bogie1.accel_roll', 'bogie2.accel_roll'], shown: 2 },
  { id: 'bogie-pitch', title: 'Bogie pitch acceleration', label: 'Pitch acceleration', channels: ['bogie1.accel_pitch', 'bogie2.accel_pitch'], shown: 2 },
  { id: 'body-z', title: 'Car body vertical acceleration', label: 'Acceleration', channels: ['body.accel_z', 'body.accel_z_over_bogie1', 'body.accel_z_over_bogie2'], shown: 3 },
  { id: 'contact', title: 'Wheel–rail contact forces', label: 'Contact force', channels: wheelLabels.map((w) => `contact.${w}.force`), shown: 2 },
  { id: 'irregularity', title: 'Rail irregularity under wheelset 1', label: 'Rail height', channels: ['irregularity.w1_left.disp_z', 'irregularity.w1_right.disp_z'], shown: 2 },
];

// Table 2 of the paper (Sperling's ride index classes): the ranges and names come from Rust;
// only the shading colours are chosen here. Classes above 4.5 are not shaded.
const BAND_COLOURS = ['#a6dba0', '#d9f0d3', '#fff2ae', '#fdcdac', '#f4a582', '#e7a3a3', '#d6604d'];
let shadedBands = null;
export function sperlingShading() {
  // Read once, after the wasm module is initialised (module evaluation comes before init).
  shadedBands ??= sperlingBands()
    .filter((b) => b.hi !== null)
    .map((b, i) => ({ lo: b.lo, hi: b.hi, colour: BAND_COLOURS[i % BAND_COLOURS.length], label: b.label }));
  return shadedBands;
}

// How a kept run "A" is drawn under the current run "B": the same colour, wide and light, so
// that B's thin line stays readable where the two coincide.
export const A_STYLE = { width: 3.4, alpha: 0.35 };
export const B_STYLE = { width: 1.4, alpha: 1 };

export const short = (name) => name.replace(/\.(accel|disp)_/, ' $1 ').replace('.force', ' force');

/** The unit shown for channel `name` of a run and the factor from its SI unit. */
export function shownUnit(run, name) {
  const i = run.info.names.indexOf(name);
  const d = run.info.display_units[i];
  return d ? { unit: d.display_unit, factor: d.display_factor } : { unit: '', factor: 1 };
}

/** summary.json of a run, as the core wrote it (the same layout as `railvib run`'s). */
export const summaryJson = (run) => new Blob([run.info.summary_json], { type: 'application/json' });

/**
 * Creates the results view in `container`. `deps`: {onError(text), title() -> the scenario
 * words for chart titles, name() -> the scenario for file names, onWindow(t0, t1)}. Returns
 * {show(run) -> Promise (the charts in view drawn), setA(run), stale(text), window, run,
 * kept, setWindow(t0, t1), impactWindow()}.
 */
export function createResults(container, deps) {
  const onError = deps.onError;
  let run = null;
  let held = null; // the run kept as "A"
  let kept = null; // "A" as compared: the run held, unless it is the one shown
  const pair = () => { kept = held && held !== run ? held : null; };
  let cmp = null;
  let win = { t0: 0, t1: 1 };
  const windowBox = el('div', { class: 'window', role: 'group', 'aria-label': 'Time window of the charts' });
  const t0 = el('input', { id: 'window-t0', type: 'number', step: 'any', min: 0, value: 0, inputmode: 'decimal', 'aria-describedby': 'window-err' });
  const t1 = el('input', { id: 'window-t1', type: 'number', step: 'any', min: 0, value: 1, inputmode: 'decimal', 'aria-describedby': 'window-err' });
  const whole = el('button', { type: 'button', id: 'window-whole', text: 'Whole run' });
  const impact = el('button', { type: 'button', id: 'window-impact', text: 'Largest impact' });
  const windowErr = el('p', { class: 'error', id: 'window-err', hidden: true, role: 'alert' });
  windowBox.append(el('label', { for: 'window-t0', text: 'Time window from (s)' }), t0,
    el('label', { for: 'window-t1', text: 'to (s)' }), t1, whole, impact,
    el('span', { class: 'note hint', text: 'Drag across a chart to zoom in, double-click to see the whole run; point or tap for the values.' }),
    windowErr);
  const abNote = el('p', { class: 'legend ab', id: 'ab-legend', hidden: true });
  const figures = el('div', { class: 'result-charts', id: 'charts-run' });
  const tables = el('div', { class: 'result-tables', id: 'tables' });
  container.append(windowBox, abNote, figures, tables);

  const views = [...resultCharts(), { id: 'sperling', title: "Sperling's ride index per window (Table 2 classes shaded)", label: 'Wz', sperling: true }];
  const state = new Map();
  const has = (r, name) => r.info.names.includes(name);
  const observer = typeof IntersectionObserver === 'function'
    ? new IntersectionObserver((entries) => {
      for (const e of entries) {
        const s = state.get(e.target.dataset.chart);
        if (!s) continue;
        s.visible = e.isIntersecting;
        if (s.visible && s.dirty) draw(s.chart);
      }
    }, { rootMargin: '300px 0px' })
    : null;

  const end = () => run?.info.duration_s ?? 1;
  const title = (chart) => `${chart.title} — ${deps.title()}`;

  function layoutOf(chart, unit) {
    return chart.sperling
      ? { title: title(chart), y_label: 'Wz', t0: win.t0, t1: win.t1, bands: sperlingShading(), steps: true }
      : { title: title(chart), y_label: `${chart.label} (${unit})`, t0: win.t0, t1: win.t1 };
  }

  function sperlingSeries() {
    const out = [];
    const add = (r, style, tag) => {
      let k = 0;
      for (const [name, s] of Object.entries(r.info.summary.sperling ?? {})) {
        const c = colour(k++);
        if (!s.windows) continue;
        out.push({ label: `${short(name)}${tag}`, colour: c, ...style,
          x: Float64Array.from(s.windows.map((w) => w.start_s)), y: Float64Array.from(s.windows.map((w) => w.value)) });
      }
    };
    if (kept) add(kept, A_STYLE, ' (A)');
    add(run, kept ? B_STYLE : {}, kept ? ' (B)' : '');
    return out;
  }

  async function seriesOf(chart, s) {
    if (chart.sperling) return { series: sperlingSeries(), unit: '' };
    const names = chart.channels.filter((c) => s.chosen.has(c) && has(run, c));
    const columns = Math.max(50, Math.min(4096, Math.round(s.canvas.clientWidth * (devicePixelRatio || 1))));
    const mine = names.length ? run.envelope(names, win.t0, win.t1, columns) : Promise.resolve([]);
    const theirs = kept && names.some((n) => has(kept, n))
      ? kept.envelope(names.filter((n) => has(kept, n)), win.t0, win.t1, columns) : Promise.resolve([]);
    const [b, a] = await Promise.all([mine, theirs]);
    const style = (c, tag, st) => ({ label: `${short(c.name)}${tag}`, colour: colour(chart.channels.indexOf(c.name)), ...st, x: c.x, y: c.y });
    const series = [...a.map((c) => style(c, ' (A)', A_STYLE)), ...b.map((c) => style(c, kept ? ' (B)' : '', kept ? B_STYLE : {}))];
    return { series, unit: b[0]?.unit ?? a[0]?.unit ?? shownUnit(run, chart.channels[0]).unit };
  }

  /** What the cross-hair shows at time t: the samples nearest t of every curve drawn. */
  async function readout(chart, s, t) {
    if (t === null) return null;
    if (chart.sperling) {
      const rows = [];
      const add = (r, tag) => {
        let k = 0;
        for (const [name, sp] of Object.entries(r.info.summary.sperling ?? {})) {
          const c = colour(k++);
          const w = (sp.windows ?? []).filter((x) => x.start_s <= t).at(-1);
          if (w) rows.push({ label: `${short(name)}${tag}`, colour: c, text: fmt(w.value, 3) });
        }
      };
      if (kept) add(kept, ' (A)');
      add(run, kept ? ' (B)' : '');
      return { title: `t = ${fmt(t, 5)} s`, rows };
    }
    const names = chart.channels.filter((c) => s.chosen.has(c) && has(run, c));
    if (!names.length) return null;
    const [b, a] = await Promise.all([run.valuesAt(names, t), kept ? kept.valuesAt(names.filter((n) => has(kept, n)), t) : null]);
    const rows = [];
    const unit = shownUnit(run, names[0]).unit;
    names.forEach((n, i) => {
      const c = colour(chart.channels.indexOf(n));
      if (a && a.values[i] !== undefined) rows.push({ label: `${short(n)} (A)`, colour: c, text: `${fmt(a.values[i], 5)} ${unit}` });
      rows.push({ label: `${short(n)}${kept ? ' (B)' : ''}`, colour: c, text: `${fmt(b.values[i], 5)} ${unit}` });
    });
    return { title: `t = ${fmt(b.time_s, 6)} s`, rows };
  }

  function build() {
    figures.replaceChildren();
    for (const chart of views) {
      if (!chart.sperling && !chart.channels.some((c) => has(run, c))) continue;
      const prev = state.get(chart.id);
      const chosen = prev?.chosen ?? new Set(chart.channels?.slice(0, chart.shown) ?? []);
      const canvas = el('canvas', { id: `chart-${chart.id}`, role: 'img', 'aria-label': chart.title });
      const plot = el('div', { class: 'plot' }, canvas);
      const s = { chart, canvas, plot, chosen, visible: false, dirty: true, seq: 0, mapping: null, series: [], unit: '' };
      const pickers = el('fieldset', { class: 'pickers' }, el('legend', { text: 'Channels' }));
      if (chart.channels) {
        for (const name of chart.channels.filter((c) => has(run, c))) {
          const id = `pick-${chart.id}-${name.replaceAll('.', '-')}`;
          const box = el('input', { type: 'checkbox', id, checked: chosen.has(name) });
          box.addEventListener('change', () => {
            if (box.checked) chosen.add(name); else chosen.delete(name);
            draw(chart);
          });
          pickers.append(el('span', { class: 'pick' }, box, el('label', { for: id },
            el('span', { class: 'swatch', style: `background:${colour(chart.channels.indexOf(name))}` }), short(name))));
        }
      }
      const exports = exportButtons(canvas, () => `${chart.id}-${deps.name()}`,
        async (w, h) => {
          // A chart not drawn yet (out of view) asks for its curves first.
          if (s.dirty || !s.series.length) Object.assign(s, await seriesOf(chart, s));
          return seriesSvg(w, h, { ...layoutOf(chart, s.unit), legend: true }, s.series);
        },
        (text) => onError(`${chart.title}: ${text}`));
      const legend = chart.sperling
        ? el('p', { class: 'legend' }, ...Object.keys(run.info.summary.sperling ?? {}).map((name, k) => el('span', { class: 'pick' },
          el('span', { class: 'swatch', style: `background:${colour(k)}` }), short(name))))
        : null;
      const figure = el('figure', { class: 'chart', 'data-chart': chart.id, id: `fig-${chart.id}`, tabindex: '-1' }, plot, legend,
        el('div', { class: 'chart-tools' }, chart.channels ? pickers : null, exports));
      figures.append(figure);
      state.set(chart.id, s);
      interact(plot, canvas, {
        mapping: () => s.mapping,
        readout: (t) => readout(chart, s, t),
        onZoom: (a, b) => setWindow(a, b),
        onReset: () => setWindow(0, end()),
      });
      observer?.observe(figure);
    }
  }

  function inView(figure) {
    const r = figure.getBoundingClientRect();
    return r.bottom > -300 && r.top < innerHeight + 300 && r.width > 0;
  }

  async function draw(chart) {
    const s = state.get(chart.id);
    if (!s || !run) return;
    // Only what is on screen is asked for and drawn; the rest when it scrolls into view.
    if (!(s.visible || inView(s.canvas)) || s.canvas.clientWidth === 0) { s.dirty = true; return; }
    s.dirty = false;
    const seq = ++s.seq;
    try {
      const { series, unit } = await seriesOf(chart, s);
      if (seq !== s.seq) return;
      s.series = series;
      s.unit = unit;
      s.mapping = drawSeries(s.canvas, layoutOf(chart, unit), series);
      s.canvas.dataset.drawn = 'true';
      s.canvas.dataset.window = `${win.t0},${win.t1}`;
    } catch (err) {
      if (seq === s.seq) onError(`${chart.title}: ${err.message ?? err}`);
    }
  }

  const drawAll = () => Promise.all(views.map((c) => draw(c)));

  function ratioText(v) { return v == null ? '–' : fmt(v, 3); }
  const cells = (list) => list.map((t, i) => el(i === 0 ? 'th' : 'td', i === 0 ? { scope: 'row', text: t } : { text: t }));
  const head = (list) => el('thead', {}, el('tr', {}, ...list.map((h) => el('th', { scope: 'col', text: h }))));
  const caption = (text) => el('caption', { text });

  function table() {
    // Every ratio B/A is the core's (`compareRuns`): null where A is missing or zero.
    const A = kept?.info;
    const B = run.info;
    const rows = [];
    for (const chart of resultCharts()) {
      for (const name of chart.channels.filter((c) => has(run, c))) {
        const { unit, factor } = shownUnit(run, name);
        const p = B.summary.peaks?.[name] ?? {};
        const rms = B.digest.channels[name]?.rms;
        const list = [name, unit];
        if (A) {
          const pa = A.summary.peaks?.[name];
          const ra = A.digest.channels[name]?.rms;
          list.push(fmt(pa?.max_abs * factor), fmt(p.max_abs * factor), ratioText(cmp.channels[name]?.max_abs),
            fmt(p.time_s), fmt(ra * factor), fmt(rms * factor), ratioText(cmp.channels[name]?.rms));
        } else {
          list.push(fmt(p.max_abs * factor), fmt(p.time_s), fmt(rms * factor));
        }
        rows.push(el('tr', { 'data-channel': name }, ...cells(list)));
      }
    }
    const channelHead = A
      ? ['Channel', 'Unit', 'Peak |x| A', 'Peak |x| B', 'Peak B/A', 'B at t (s)', 'rms A', 'rms B', 'rms B/A']
      : ['Channel', 'Unit', 'Peak |x|', 'at t (s)', 'rms'];
    const channels = el('table', { class: 'summary channels', id: 'table-channels' },
      caption(A ? 'Channels: run A (kept), run B (current) and B/A' : 'Channels'), head(channelHead), el('tbody', {}, ...rows));

    const sp = Object.entries(B.summary.sperling ?? {}).map(([name, s]) => {
      const a = A?.summary.sperling?.[name];
      const list = A
        ? [name, a?.overall != null ? fmt(a.overall, 3) : (a?.error ?? '–'), s.error ?? fmt(s.overall, 3), ratioText(cmp.sperling[name]), s.rating ?? '', fmt(s.window_s, 3)]
        : [name, s.error ?? fmt(s.overall, 3), s.rating ?? '', fmt(s.window_s, 3)];
      return el('tr', { 'data-channel': name }, ...cells(list));
    });
    const sperling = el('table', { class: 'summary sperling', id: 'table-sperling' }, caption("Sperling's ride index (vertical, amplitude form)"),
      head(A ? ['Channel', 'Wz A', 'Wz B', 'B/A', 'Rating of B (Table 2)', 'Window (s)'] : ['Channel', 'Wz', 'Rating (Table 2)', 'Window (s)']),
      el('tbody', {}, ...sp));

    // EN 12299 (vertical only: N_MV's vertical part 6·aZP95 is a lower bound of N_MV).
    const cf = Object.entries(B.summary.comfort ?? {}).map(([name, c]) => {
      const a = A?.summary.comfort?.[name];
      const blocks = c.error ? c.error : `${c.blocks}${c.covers_5_min ? '' : ' (standard: 60)'}`;
      const nmv = (x) => (x?.error || x?.n_mv_vertical_part == null ? '–' : fmt(x.n_mv_vertical_part, 3));
      const list = A
        ? [name, fmt(a?.wb_rms_m_s2, 3), fmt(c.wb_rms_m_s2, 3), nmv(a), nmv(c), ratioText(cmp.n_mv_vertical_part[name]),
          c.rating_at_best ? `${c.rating_at_best} at best` : '–', blocks]
        : [name, fmt(c.wb_rms_m_s2, 3), c.error ? '–' : fmt(c.cc_max_m_s2, 3), nmv(c), c.rating_at_best ? `${c.rating_at_best} at best` : '–', blocks];
      return el('tr', { 'data-channel': name }, ...cells(list));
    });
    const comfort = el('table', { class: 'summary comfort', id: 'table-comfort' },
      caption('EN 12299 comfort, vertical only (the model has no lateral motion): 6·aZP95 is a lower bound of N_MV, so its class is the best the ride can be'),
      head(A ? ['Channel', 'Wb rms A (m/s²)', 'Wb rms B (m/s²)', '6·aZP95 A', '6·aZP95 B', 'B/A', 'EN 12299 class of B', '5 s blocks']
        : ['Channel', 'Wb rms (m/s²)', 'Cc max, 5 s (m/s²)', '6·aZP95 ≤ N_MV', 'EN 12299 class', '5 s blocks']),
      el('tbody', {}, ...cf));

    const st = B.summary.static ?? {};
    const sa = A?.summary.static;
    const kN = (n) => fmt(n / 1e3, 5);
    const lost = (r, w) => fmt(r.info.summary.contact_loss?.[w]?.total_s ?? 0, 3);
    const loads = el('table', { class: 'summary loads', id: 'table-loads' }, caption('Static wheel loads'),
      head(A ? ['Wheel', 'Load A (kN)', 'Load B (kN)', 'B/A', 'Contact lost A (s)', 'Contact lost B (s)'] : ['Wheel', 'Load (kN)', 'Contact lost (s)']),
      el('tbody', {}, ...(st.wheels ?? []).map((w, i) => el('tr', {}, ...cells(A
        ? [w, kN(sa.wheel_loads_n[i]), kN(st.wheel_loads_n[i]), ratioText(cmp.static_loads[i]), lost(kept, w), lost(run, w)]
        : [w, kN(st.wheel_loads_n[i]), lost(run, w)])))));
    // The suspension's static compression: a linear model holds any value, a real suspension
    // reaches its stops after some 0.05 m (primary) and 0.2 m (secondary).
    const mm = (v) => `${fmt(v * 1e3, 4)} mm`;
    const deflection = el('table', { class: 'summary deflection', id: 'static-deflection' },
      caption('Static suspension compression'),
      A ? head(['', 'A', 'B', 'B/A']) : null,
      el('tbody', {}, ...[['Primary (bogie below axles)', 'primary_deflection_m', 0], ['Secondary (body below bogies)', 'secondary_deflection_m', 1]]
        .filter(([, key]) => st[key] != null)
        .map(([label, key, i]) => el('tr', {}, ...cells(A ? [label, mm(sa[key]), mm(st[key]), ratioText(cmp.deflection[i])] : [label, mm(st[key])])))));

    const modesB = B.summary.modes_hz ?? [];
    const modesA = A?.summary.modes_hz ?? [];
    const modes = el('table', { class: 'summary modes', id: 'table-modes' }, caption('Natural frequencies of the car on a rigid track'),
      head(A ? ['Mode', 'f A (Hz)', 'f B (Hz)', 'B/A', 'Dominant (B)'] : ['Mode', 'f (Hz)', 'Dominant']),
      el('tbody', {}, ...modesB.map((f, i) => el('tr', {}, ...cells(A
        ? [String(i + 1), fmt(modesA[i], 4), fmt(f, 4), ratioText(cmp.modes_hz[i]), B.summary.modes_dominant?.[i] ?? '']
        : [String(i + 1), fmt(f, 4), B.summary.modes_dominant?.[i] ?? ''])))));

    const s = B.summary;
    const info = el('p', { class: 'run-info', id: 'run-info',
      text: `Run time ${fmt(s.run_time_s, 3)} s in this browser for ${fmt(B.duration_s, 4)} s simulated: ${s.steps} steps of ${fmt(s.time_step_s * 1e6, 4)} µs, ${s.dof} degrees of freedom, ${s.samples} samples per channel.` });
    const wrap = (t, label) => tableScroll(t, label);
    tables.replaceChildren(info, wrap(channels, 'Channels'), wrap(sperling, "Sperling's ride index"), wrap(comfort, 'EN 12299 comfort'),
      el('div', { class: 'side-tables' }, wrap(loads, 'Static wheel loads'), wrap(deflection, 'Static suspension compression'), wrap(modes, 'Natural frequencies')));
  }

  function syncInputs() {
    t0.value = String(Number(win.t0.toPrecision(6)));
    t1.value = String(Number(win.t1.toPrecision(6)));
    t0.max = String(end()); t1.max = String(end());
    for (const i of [t0, t1]) i.removeAttribute('aria-invalid');
    windowErr.hidden = true;
  }

  /** Shows [a, b] (s) in every chart (clipped to the run); returns the redraw. */
  function setWindow(a, b) {
    const e = end();
    const lo = Math.max(0, Math.min(a, b));
    const hi = Math.min(e, Math.max(a, b));
    win = hi > lo ? { t0: lo, t1: hi } : { t0: 0, t1: e };
    syncInputs();
    deps.onWindow?.(win.t0, win.t1);
    return drawAll();
  }

  /** The window typed in the inputs, or why it cannot be used. */
  function typedWindow() {
    const e = end();
    const a = t0.value.trim() === '' ? NaN : Number(t0.value);
    const b = t1.value.trim() === '' ? NaN : Number(t1.value);
    if (!Number.isFinite(a)) return { error: 'The window’s start is not a number.', field: t0 };
    if (!Number.isFinite(b)) return { error: 'The window’s end is not a number.', field: t1 };
    if (a < 0 || a >= e) return { error: `The window must start between 0 and ${fmt(e, 6)} s (the run’s end).`, field: t0 };
    if (b <= a) return { error: `The window must end after its start (${fmt(a, 6)} s).`, field: t1 };
    if (b > e) return { error: `The window must end by ${fmt(e, 6)} s (the run’s end).`, field: t1 };
    return { a, b };
  }

  function applyTyped() {
    if (!run) return;
    const w = typedWindow();
    for (const i of [t0, t1]) i.removeAttribute('aria-invalid');
    if (w.error) {
      windowErr.textContent = `${w.error} The charts keep ${fmt(win.t0, 6)}–${fmt(win.t1, 6)} s.`;
      windowErr.hidden = false;
      w.field.setAttribute('aria-invalid', 'true');
      return;
    }
    setWindow(w.a, w.b);
  }
  t0.addEventListener('change', applyTyped);
  t1.addEventListener('change', applyTyped);
  for (const i of [t0, t1]) i.addEventListener('keydown', (e) => { if (e.key === 'Enter') applyTyped(); });
  whole.addEventListener('click', () => run && setWindow(0, end()));

  const impactWindow = () => run?.info.reading?.impact?.window_s ?? null;
  impact.addEventListener('click', () => {
    const w = impactWindow();
    if (w) setWindow(w[0], w[1]);
  });

  function abLegend() {
    const labels = kept ? deps.labels() : null;
    abNote.hidden = !labels;
    if (!labels) return;
    abNote.replaceChildren(el('span', { class: 'ab-a', text: `Wide light lines: ${labels.a} (kept)` }),
      el('span', { class: 'ab-b', text: `thin lines: ${labels.b} (current)` }));
  }

  /** Shows run `r`; the charts in view are drawn when the returned promise resolves. */
  function show(r) {
    const first = run === null;
    container.hidden = false;
    run = r;
    pair();
    cmp = kept ? compareRuns(kept.info.digest, run.info.digest) : null;
    impact.disabled = !impactWindow();
    // A comparison opens on the largest impact (the whole run is one click away); a single
    // run on the whole record, or on the window shown before where it still fits.
    // The window around the largest impact of B, widened to hold A's too where A has one.
    const w = impactWindow();
    const wa = kept?.info.reading?.impact?.window_s;
    if (kept && w) {
      const lo = Math.max(0, wa ? Math.min(w[0], wa[0]) : w[0]);
      const hi = Math.min(end(), wa ? Math.max(w[1], wa[1]) : w[1]);
      win = hi > lo ? { t0: lo, t1: hi } : { t0: w[0], t1: w[1] };
    }
    else if (first || win.t1 > end() || win.t0 >= end() || !kept) win = { t0: 0, t1: end() };
    syncInputs();
    build();
    abLegend();
    table();
    container.classList.remove('stale');
    return drawAll();
  }

  redrawOnResize(container, () => run && drawAll());

  return {
    show,
    setA(a) {
      held = a;
      pair();
      cmp = kept && run ? compareRuns(kept.info.digest, run.info.digest) : null;
      if (run) { abLegend(); drawAll(); table(); }
    },
    /** Marks the results as older than the form (or the cancelled run); null: current. */
    stale(on) { container.classList.toggle('stale', Boolean(on)); },
    setWindow,
    impactWindow,
    get window() { return win; },
    get run() { return run; },
    /** The run kept as "A" (also while it is the run shown, before a run B). */
    get kept() { return held; },
  };
}
