// The Validation view: the paper's study beside railvib's numbers and the analytical checks.
// Every comparison three ways: the paper's number, railvib with the paper's assumptions (the
// presets paper, paper-rough, paper-local), railvib's full model, with what each assumption
// does to it and, at the top, how many comparisons fall within x1.5 and x2 of the paper.
// It opens on the report shipped with the page (www/validation/study.json, written together
// with docs/VALIDATION.md by pkg-scripts/validation.sh, so the two never disagree); "Run the
// study in this browser" runs every case on the pool of module workers (pool.js, worker.js, up
// to navigator.hardwareConcurrency at once), assembles the same report on the main thread and
// draws the figures in the style of the paper's Figs. 5-11 with plotters, the paper's model
// beside the full model.
// The report, its tables, the figures' channels and windows are the core's (src/study/ through
// the wasm study bindings); this module only lays them out.
import {
  studyOptions, studyJobs, assembleStudy, studyTables, studyFigures, drawSeries, seriesSvg, version,
} from './pkg/railvib.js';
import { MSG, messageOf } from './protocol.js';
import { runPool, poolSize, Cancelled } from './pool.js';
import { el, seconds, timeLeft, exportButtons, redrawOnResize, singleTask } from './ui.js';
import { sperlingShading } from './results.js';

const SHIPPED = new URL('./validation/study.json', import.meta.url);
// Study workers load worker.js under their own URL, so that they can be told from the page's
// own worker (the tests count them).
const WORKER = new URL('./worker.js?role=study', import.meta.url);

/** The DOM nodes of a cell or paragraph (a list of spans from the core). */
function spans(cell) {
  return cell.map((s) => {
    if (s.kind === 'code') return el('code', { text: s.text });
    if (s.kind === 'strong') return el('strong', { text: s.text });
    if (s.kind === 'break') return el('br');
    return document.createTextNode(s.text);
  });
}

/** A table of the core's model: caption, column headers, a row header per row; scrolls
 * horizontally inside its box on narrow screens. */
function tableOf(t) {
  const table = el('table', { class: 'summary study-table', id: `study-${t.id}`, 'data-table': t.id },
    el('caption', { text: t.caption }),
    el('thead', {}, el('tr', {}, ...t.columns.map((c) => el('th', { scope: 'col' }, ...spans(c))))),
    el('tbody', {}, ...t.rows.map((r) => el('tr', { 'data-key': r.key },
      ...r.cells.map((c, i) => el(i === 0 ? 'th' : 'td', i === 0 ? { scope: 'row' } : {}, ...spans(c)))))));
  return el('div', { class: 'table-scroll', tabindex: 0, role: 'region', 'aria-label': t.caption }, table);
}

/** Creates the view in `panel`; returns { show() } (show loads the shipped report once). */
export function createValidation(panel, { showProblem }) {
  const status = el('p', { class: 'study-status', id: 'study-status', role: 'status', 'aria-live': 'polite' });
  const runButton = el('button', { type: 'button', id: 'study-run', class: 'primary', text: 'Run the study in this browser' });
  const cancelButton = el('button', { type: 'button', id: 'study-cancel', text: 'Cancel', disabled: true });
  const shortBox = el('input', { type: 'checkbox', id: 'study-shortened' });
  const bar = el('progress', { id: 'study-progress', max: 100, value: 0, 'aria-label': 'Study done' });
  const barText = el('span', { id: 'study-progress-text' });
  const jobList = el('ul', { class: 'study-jobs', id: 'study-jobs' });
  const progressBox = el('div', { class: 'progress', id: 'study-progress-box', hidden: true }, bar, barText);
  const source = el('p', { class: 'study-source', id: 'study-source' });
  const tables = el('div', { class: 'study-tables', id: 'study-tables' });
  const figures = el('section', { class: 'study-figures', id: 'study-figures', hidden: true, 'aria-labelledby': 'study-figures-title' });

  panel.append(
    el('p', { class: 'note', text: 'railvib re-runs the study of section 3 of Steišūnas, Bureika & Gorbunov (2019) twice — with the paper\'s own assumptions (its 1 mm × 20 mm flat as an equivalent dip, its FE zone under the flat wheelset) and with railvib\'s full model (the 1 mm haversine flat, the continuous FE rail) — and sets both beside the paper\'s numbers: the ratios, what replacing each assumption does to the value, whether the direction of each finding holds, the most likely reason for a difference. The analytical checks set the engine, the excitations and the comfort analysis against closed forms. The discussion of every difference is in docs/VALIDATION.md of the repository, which holds the same tables.' }),
    el('div', { class: 'controls', role: 'group', 'aria-label': 'Run the study' },
      el('div', { class: 'buttons' }, runButton, cancelButton,
        el('span', { class: 'study-option' }, shortBox, el('label', { for: 'study-shortened', text: ' Shortened study (1.5 s runs instead of 10 s, no sensitivity case)' }))),
      progressBox, jobList),
    status, source, tables, figures);

  let loaded = false;
  const task = singleTask(setRunning); // the study's pool, if one runs
  const series = new Map(); // case id -> { time, channels: Map(name -> Float64Array), result }
  let figureList = [];

  function showReport(report, origin) {
    const t = studyTables(report);
    const footer = t.footer ? el('p', { class: 'note' }, ...spans(t.footer)) : null;
    // The agreement with the paper's numbers, one line per column of railvib's values, first.
    const summary = el('ul', { class: 'study-summary', id: 'study-summary', 'aria-label': 'Agreement with the paper\'s numbers' },
      ...t.summary.map((line) => el('li', {}, ...spans(line))));
    tables.replaceChildren(
      el('h3', { text: '1. The study' }),
      summary,
      el('p', { class: 'study-intro' }, ...spans(t.intro)),
      ...t.study.map(tableOf),
      footer,
      el('h3', { text: '2. Analytical checks' }),
      tableOf(t.checks));
    const kind = report.shortened ? `shortened study (${report.options.duration_s} s runs)` : `full study (${report.options.duration_s} s runs, as the paper)`;
    const time = report.wall_time_s != null ? ` in ${seconds(report.wall_time_s)}` : '';
    source.textContent = origin.browser
      ? `Shown: the study run in this browser just now — ${kind}, railvib ${report.version} (this page's module, ${version()}), ${origin.cases} cases and the checks on ${origin.workers} worker${origin.workers === 1 ? '' : 's'}${time}.`
      : `Shown: the study shipped with this page — ${kind}, railvib ${report.version}, run natively${time} by pkg-scripts/validation.sh, the same report as docs/VALIDATION.md. This page's module is railvib ${version()}.`;
    panel.dataset.source = origin.browser ? 'browser' : 'shipped';
  }

  async function loadShipped() {
    status.textContent = 'Loading the shipped study…';
    try {
      const response = await fetch(SHIPPED);
      if (!response.ok) throw new Error(`HTTP ${response.status} for ${SHIPPED.pathname}`);
      const report = await response.json();
      showReport(report, { browser: false });
      status.textContent = '';
    } catch (err) {
      status.textContent = 'The shipped study could not be shown; run it in this browser instead.';
      showProblem(`Validation: ${messageOf(err)}`, 'validation');
    }
  }

  function setRunning(on) {
    runButton.disabled = on;
    cancelButton.disabled = !on;
    shortBox.disabled = on;
    progressBox.hidden = !on;
    panel.dataset.running = String(on);
  }

  async function runStudy() {
    if (task.busy) return;
    let options;
    let jobs;
    try {
      options = studyOptions(shortBox.checked);
      // The cases and the checks with their costs, as the core runs them: heaviest first.
      jobs = studyJobs(options).sort((a, b) => b.cost - a.cost);
    } catch (err) {
      status.textContent = 'The study could not be started.';
      showProblem(`Validation: ${messageOf(err)}`, 'validation');
      return;
    }
    const cases = jobs.filter((j) => j.kind === 'case');
    const nWorkers = poolSize(jobs.length);
    const started = performance.now();
    status.textContent = `Running ${cases.length} cases and the checks on ${nWorkers} worker${nWorkers === 1 ? '' : 's'}…`;
    const items = new Map(jobs.map((j) => {
      const state = el('span', { class: 'state', text: 'waiting' });
      const li = el('li', { 'data-job': j.id }, el('span', { text: `${j.id === 'checks' ? '' : `${j.id}: `}${j.label} ` }), state);
      return [j.id, { li, state }];
    }));
    jobList.replaceChildren(...[...items.values()].map((i) => i.li));

    const progress = ({ fraction, done }) => {
      const elapsed = (performance.now() - started) / 1000;
      bar.value = Math.round(fraction * 100);
      barText.textContent = `${done} of ${jobs.length} done (${cases.length} cases and the checks), ${Math.round(fraction * 100)} %, ${seconds(elapsed)} elapsed${done < jobs.length ? timeLeft(elapsed, fraction, 0.02) : ''}`;
    };
    progress({ fraction: 0, done: 0 });

    const pool = runPool({
      jobs,
      size: nWorkers,
      makeWorker: () => new Worker(WORKER, { type: 'module' }),
      weight: (job) => job.cost,
      request: (client, job, onFraction) => (job.kind === 'checks'
        ? client.request(MSG.STUDY_CHECKS)
        : client.request(MSG.STUDY_CASE, { case: job.id, options }, onFraction)),
      onStart: (job) => { items.get(job.id).state.textContent = 'running'; },
      onJobProgress: (job, fraction) => { items.get(job.id).state.textContent = `${Math.round(fraction * 100)} %`; },
      onAnswer: (job) => { items.get(job.id).state.textContent = `done (${seconds((performance.now() - started) / 1000)})`; },
      onProgress: progress,
    });
    await task.run(pool, pool.promise, (answers) => {
      const wall = (performance.now() - started) / 1000;
      const results = new Map(answers.map((a) => [a.job.id, a.row]));
      const report = assembleStudy(options, cases.map((c) => results.get(c.id).result), results.get('checks'), wall);
      // The previous study's figures stay until this one has succeeded.
      series.clear();
      for (const c of cases) {
        const out = results.get(c.id);
        series.set(c.id, {
          time: out.time_s,
          channels: new Map(out.names.map((n, i) => [n, out.samples[i]])),
          result: out.result,
        });
      }
      showReport(report, { browser: true, cases: cases.length, workers: nWorkers });
      figureList = studyFigures(options);
      buildFigures();
      status.textContent = `Study complete: ${cases.length} cases of ${options.duration_s} s and the checks in ${seconds(wall)} on ${nWorkers} worker${nWorkers === 1 ? '' : 's'}; the tables and figures below are from this run.`;
      panel.dataset.studyRuns = String(Number(panel.dataset.studyRuns ?? 0) + 1);
    }, (err) => {
      status.textContent = 'The study failed.';
      showProblem(`Validation: the study stopped: ${messageOf(err)}`, 'validation');
    }, (err) => err instanceof Cancelled);
  }

  function cancel() {
    const pool = task.cancel();
    if (!pool) return;
    // The workers are busy inside wasm: terminating them is what stops them.
    pool.cancel();
    for (const li of jobList.querySelectorAll('.state')) if (!/^done/.test(li.textContent)) li.textContent = 'cancelled';
    status.textContent = 'Study cancelled: its workers were stopped. The tables still show the previous study.';
  }

  // Figures: one <figure> per paper figure, one canvas per panel.
  const panels = [];
  function curveData(c) {
    const s = series.get(c.case);
    if (!s) return null;
    if (c.sperling) {
      const sp = s.result.sperling?.[c.channel];
      if (!sp) return null;
      return { label: c.label, colour: c.colour, x: Float64Array.from(sp.windows.map((w) => w.start_s)), y: Float64Array.from(sp.windows.map((w) => w.value)) };
    }
    const y = s.channels.get(c.channel);
    if (!y) return null;
    const scaled = c.scale === 1 ? y : y.map((v) => v * c.scale);
    return { label: c.label, colour: c.colour, x: s.time, y: scaled };
  }
  function layoutOf(p, legend = false) {
    return p.sperling
      ? { title: p.title, y_label: p.y_label, t0: p.t0, t1: p.t1, bands: sperlingShading(), steps: true, legend }
      : { title: p.title, y_label: p.y_label, t0: p.t0, t1: p.t1, legend };
  }

  function buildFigures() {
    panels.length = 0;
    const nodes = figureList.map((f) => {
      // One row per pair of panels: the paper's model beside the full model.
      const pairs = new Map();
      for (const p of f.panels) {
        if (!pairs.has(p.pair)) pairs.set(p.pair, el('div', { class: 'pair', 'data-pair': p.pair }));
        const data = p.curves.map(curveData).filter(Boolean);
        const canvas = el('canvas', { id: `chart-${p.id}`, role: 'img', 'aria-label': `${f.paper} ${p.title}` });
        const exports = exportButtons(canvas, p.id, (w, h) => seriesSvg(w, h, layoutOf(p, true), data),
          (text) => showProblem(`${f.paper}: ${text}`, 'validation'), [640, 280]);
        const legend = el('p', { class: 'legend' }, ...data.map((d) => el('span', { class: 'pick' },
          el('span', { class: 'swatch', style: `background:${d.colour}` }), d.label)));
        pairs.get(p.pair).append(el('div', { class: 'panel', 'data-panel': p.id, 'data-model': p.model }, canvas, legend,
          el('div', { class: 'chart-tools' }, exports)));
        panels.push({ canvas, layout: p, data, paper: f.paper });
      }
      const moved = f.panels.filter((p) => p.shifted && p.model === 'full').map((p) => `(${p.letter}) ${p.t0}–${p.t1} s`);
      const note = moved.length ? el('p', { class: 'note', text: `Shortened study: the paper's windows do not fit the ${f.panels[0].t1} s runs; shown instead: ${moved.join(', ')}.` }) : null;
      return el('figure', { class: 'chart study-figure', 'data-figure': f.id },
        el('h4', { text: `${f.paper} — ${f.title}` }), note, el('div', { class: 'panels' }, ...pairs.values()), el('figcaption', { text: f.caption }));
    });
    figures.replaceChildren(el('h3', { id: 'study-figures-title', text: "3. Figures in the style of the paper's Figs. 5–11: the paper's model beside railvib's full model (railvib's traces, this run)" }), ...nodes);
    figures.hidden = false;
    drawFigures();
  }

  function drawFigures() {
    for (const p of panels) {
      // Hidden (another view is shown): drawn when the view is shown again.
      if (p.canvas.clientWidth === 0) continue;
      try {
        drawSeries(p.canvas, layoutOf(p.layout), p.data);
        p.canvas.dataset.drawn = 'true';
      } catch (err) {
        showProblem(`${p.paper} ${p.layout.title}: ${messageOf(err)}`, 'validation');
      }
    }
  }

  // Redraw at the new size when the layout changes (rotation, window resize, zoom).
  redrawOnResize(figures, drawFigures, () => !figures.hidden);

  runButton.addEventListener('click', runStudy);
  cancelButton.addEventListener('click', cancel);

  return {
    show() {
      if (!loaded) { loaded = true; loadShipped(); }
      // Canvases drawn while the view was hidden had no size: draw them now.
      if (panels.length) requestAnimationFrame(drawFigures);
    },
  };
}
