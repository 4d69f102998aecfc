// The page: feature checks, the generated form, runs (each kept by the worker that computed
// it, runs.js), the results card, charts, spectrum and tables, comparison, presets, parameter
// files, shareable links that follow the form, and downloads.
import init, {
  parseMeasured, validate, specs as coreSpecs, defaults as coreDefaults, version as coreVersion,
  presets, preset, scenario, compareLabels, explainViolations, readParamFile, stableTimeStep, toDisplay,
} from './pkg/railvib.js';
import { messageOf } from './protocol.js';
import { buildForm } from './form.js';
import { createCharts } from './charts.js';
import { createResults, summaryJson } from './results.js';
import { createCard } from './card.js';
import { createSpectrum } from './spectrum.js';
import { createRuns } from './runs.js';
import { el, fmt, download, seconds, timeLeft, singleTask } from './ui.js';
import { encodeHash, decodeHash } from './share.js';
import { createValidation } from './validation.js';
import { createSweep } from './sweep.js';

const $ = (id) => document.getElementById(id);
const status = $('status');
const problems = $('problems');

/** Shows a problem above the form (text or nodes); `kind` groups what is replaced together. */
function showProblem(content, kind = 'failure') {
  problems.hidden = false;
  const p = el('p', { 'data-kind': kind });
  p.append(...(Array.isArray(content) ? content : [content]));
  problems.append(p);
}

function clearProblems(kind) {
  for (const p of problems.querySelectorAll(`[data-kind="${kind}"]`)) p.remove();
  problems.hidden = problems.childElementCount === 0;
}

/** What this browser lacks of what the page needs, by name. */
async function missingFeatures() {
  const missing = [];
  if (typeof WebAssembly !== 'object' || typeof WebAssembly.instantiate !== 'function') {
    missing.push('WebAssembly');
  }
  if (typeof Worker !== 'function') {
    missing.push('Web Workers');
  } else {
    // A browser that ignores {type: 'module'} never reads the option.
    let moduleWorkers = false;
    const url = URL.createObjectURL(new Blob([''], { type: 'text/javascript' }));
    try {
      new Worker(url, { get type() { moduleWorkers = true; return 'module'; } }).terminate();
    } catch { /* reported below */ }
    URL.revokeObjectURL(url);
    if (!moduleWorkers) missing.push('module workers (new Worker(url, {type: "module"}))');
  }
  if (!document.createElement('canvas').getContext?.('2d')) missing.push('the 2D canvas');
  if (typeof structuredClone !== 'function') missing.push('structuredClone');
  return missing;
}

const newWorker = () => new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });

const VIEWS = ['run', 'sweep', 'validation'];
// A link asking for more simulated time than this is run only when asked to (s).
const LONG_RUN_S = 20;
// A link's notice names this many of the entries it could not use, then counts the rest.
const NAMED_ENTRIES = 5;

// Longest entry a link's notice repeats: room for a key, a shortened value and the core's
// whole reason (a reason names the field by its label and says what would be accepted).
const ENTRY_MAX = 400;

/** `list` of texts, the first NAMED_ENTRIES of them, then how many more. */
function summarize(list) {
  const cut = (t) => (t.length > ENTRY_MAX ? `${t.slice(0, ENTRY_MAX - 1)}…` : t);
  const shown = list.slice(0, NAMED_ENTRIES).map(cut).join('; ');
  return list.length > NAMED_ENTRIES ? `${shown}; and ${list.length - NAMED_ENTRIES} more` : shown;
}

async function start() {
  const missing = await missingFeatures();
  if (missing.length) {
    status.textContent = 'railvib cannot run in this browser.';
    showProblem(`This browser lacks: ${missing.join('; ')}. Use a current Chromium, Firefox or Safari.`);
    return;
  }

  // The main thread loads the module to build the form and draw the charts; every run has a
  // worker of its own (runs.js), which loads while the page starts.
  await init();
  const specs = coreSpecs();
  const defaults = coreDefaults();
  const version = coreVersion();
  const runs = createRuns(newWorker);

  const charts = createCharts($('charts'), showProblem);
  const card = createCard($('card-box'));
  let labels = null; // A/B labels (compareLabels) while a run A is kept
  const scenarioOf = (run) => run?.info.reading?.scenario ?? scenario(run.info.params);
  const results = createResults($('results'), {
    onError: showProblem,
    title: () => (labels ?? { text: scenarioOf(results.run).text }).text,
    name: () => (labels ? `${scenarioOf(results.run).slug}-vs-${scenarioOf(results.kept).slug}` : scenarioOf(results.run).slug),
    labels: () => labels,
    onWindow: () => spectrum.update(),
  });
  const spectrum = createSpectrum($('spectrum'), {
    results,
    onError: showProblem,
    title: () => (labels ?? { text: scenarioOf(results.run).text }).text,
    name: () => scenarioOf(results.run).slug,
  });
  const validation = createValidation($('view-validation'), { showProblem });
  let sequence = 0;
  let timer = 0;
  let valid = false;
  let linkReady = false; // the URL follows the form once a link in it has been read
  let staleReason = null;
  let lastExplained = []; // the violations of the last check, told by label
  const task = singleTask(setRunning); // the run in its worker, if any
  let view = 'run';
  // The link keys each view adds to the hash ({key: value}, keys `sweep.*`), by view name.
  const viewExtras = {};
  const narrow = matchMedia('(max-width: 820px)');
  const paramsBox = $('params-box');

  const form = buildForm($('params-form'), specs, defaults, () => {
    clearTimeout(timer);
    timer = setTimeout(check, 120);
  }, parseMeasured);

  /** Links that jump to the fields of `explained` violations, by their labels. */
  function fieldLinks(explained) {
    const out = [];
    explained.forEach((v, i) => {
      if (i) out.push(', ');
      const a = el('a', { href: `#f-${v.path.replaceAll('.', '-')}`, class: 'field-link', 'data-path': v.path, text: v.label });
      a.addEventListener('click', (e) => {
        e.preventDefault();
        if (!form.focusField(v.path)) a.blur();
      });
      out.push(a);
    });
    return out;
  }

  const sameRun = (params, run) => run
    && encodeHash(params, specs, defaults) === encodeHash(run.info.params, specs, defaults)
    && JSON.stringify(params.irregularity?.measured ?? null) === JSON.stringify(run.info.params.irregularity?.measured ?? null);

  /** Marks the results as older than the form, or as current again. */
  function markStale(params) {
    const run = results.run;
    if (!run) return;
    let reason = null;
    if (staleReason) reason = staleReason;
    else if (!sameRun(params, run)) reason = 'The parameters have changed since this run: the results below are of the run shown, not of the form. Run again to update them.';
    card.stale(reason);
    results.stale(reason);
    $('spectrum').classList.toggle('stale', Boolean(reason));
    document.body.dataset.stale = String(Boolean(reason));
  }

  function paramsSummary(params) {
    let text = '';
    try { text = `${scenario(params).text}, ${toDisplay(params.simulation.duration_s, 0)} s`; } catch { text = 'some values are not readable'; }
    $('params-summary').textContent = text;
  }

  async function check() {
    const mine = ++sequence;
    const params = form.read();
    let violations;
    try {
      // On the main thread: reading and checking the tree is quick, and it must not wait
      // behind a run in a worker.
      violations = validate(params);
    } catch (err) {
      if (mine === sequence) status.textContent = `The parameters could not be checked: ${messageOf(err)}`;
      return null;
    }
    if (mine !== sequence) return null; // a newer edit is being checked
    const explained = explainViolations(violations);
    clearProblems('violation');
    for (const v of form.mark(explained)) {
      showProblem([...fieldLinks([v]), `: ${v.constraint} (is ${v.value})`], 'violation');
    }
    valid = violations.length === 0;
    shareNote(params);
    const stable = valid ? stableTimeStep(params) : undefined;
    form.note('simulation.time_step_s', stable ? `For these parameters the largest stable step is ${toDisplay(Number(stable.toPrecision(4)), 0)} s (the explicit integration's limit); a larger one is refused.` : '');
    paramsSummary(params);
    if (linkReady) updateLink();
    markStale(params);
    if (!task.busy) {
      if (valid) {
        status.textContent = `railvib ${version}: parameters valid.`;
        charts.update(params);
      } else {
        const n = violations.length;
        status.replaceChildren(`${n} invalid value${n === 1 ? '' : 's'}, marked at ${n === 1 ? 'its field' : 'their fields'} (`,
          ...fieldLinks(explained), `); Run is refused until ${n === 1 ? 'it is' : 'they are'} corrected.`);
        charts.stale();
      }
    }
    lastExplained = explained;
    return violations;
  }

  // The shareable link as the form stands.
  function updateLink() {
    const params = form.read();
    const extras = { view: view === 'run' ? null : view, ...(viewExtras[view]?.() ?? {}) };
    const hash = encodeHash(params, specs, defaults, extras);
    history.replaceState(null, '', hash === '#v1' ? location.pathname + location.search : hash);
    shareNote(params);
    return new URL(hash === '#v1' ? location.pathname : hash, location.href).href;
  }

  // Names what a link cannot carry.
  function shareNote(params) {
    const note = $('share-note');
    if (params.irregularity.kind === 'measured') {
      note.hidden = false;
      note.textContent = 'The measured irregularity profile is a file and does not travel in the link: whoever opens it must upload the same CSV.';
    } else {
      note.hidden = true;
    }
  }

  // Views: Run and Speed sweep share the parameter form; Validation stands alone.
  function showView(name) {
    view = VIEWS.includes(name) ? name : 'run';
    document.body.dataset.view = view;
    for (const b of document.querySelectorAll('.views [data-view]')) {
      b.setAttribute('aria-pressed', String(b.dataset.view === view));
    }
    for (const panel of document.querySelectorAll('[data-view-panel]')) {
      panel.hidden = panel.dataset.viewPanel !== view;
    }
    if (view === 'validation') validation.show();
    if (view === 'sweep') paramsBox.open = true;
    if (linkReady) updateLink();
  }
  for (const b of document.querySelectorAll('.views [data-view]')) {
    b.addEventListener('click', () => showView(b.dataset.view));
  }

  // The speed sweep: the form's parameters on a pool of its own workers (sweep.js, pool.js).
  const sweep = createSweep($('view-sweep'), {
    readParams: () => form.read(),
    check,
    setStatus: (text) => { status.textContent = text; },
    showProblem,
    clearProblems,
    updateLink,
    copyLink,
    makeWorker: newWorker,
  });
  viewExtras.sweep = () => sweep.extras();

  let startedBy = null; // the control that started the run keeps the focus after it
  function setRunning(on) {
    // Run stays focusable during a run (a disabled button would drop the focus to the page).
    $('run').setAttribute('aria-disabled', String(on));
    $('run').classList.toggle('busy', on);
    $('cancel').disabled = !on;
    $('progress-box').hidden = !on;
    document.body.dataset.running = String(on);
    if (!on) {
      const active = document.activeElement;
      if (!active || active === document.body || active.disabled) {
        const back = startedBy && document.contains(startedBy) && !startedBy.disabled && !startedBy.hidden ? startedBy : $('run');
        back.focus({ preventScroll: true });
      }
    }
  }

  function labelsFor(run) {
    return results.kept && run !== results.kept ? compareLabels(results.kept.info.params, run.info.params) : null;
  }

  async function showRun(run) {
    try {
      await showResults(run);
    } catch (err) {
      status.textContent = 'The run completed, but its results could not be shown.';
      showProblem(`Showing the results failed: ${messageOf(err)}`, 'run');
      console.error(err);
    }
  }

  async function showResults(run) {
    performance.mark('railvib-run-done');
    staleReason = null;
    labels = labelsFor(run);
    card.show(run, labels ? results.kept : null, labels);
    performance.mark('railvib-card');
    $('results').hidden = false;
    $('spectrum').hidden = false;
    if (narrow.matches) paramsBox.open = false; // on a phone the answers come next
    $('keep-a').disabled = false;
    $('downloads').hidden = false;
    await results.show(run);
    spectrum.update();
    performance.mark('railvib-drawn');
    markStale(form.read());
    const s = run.info.summary;
    status.textContent = `Run complete: ${fmt(run.info.duration_s, 6)} s simulated in ${s.run_time_s.toFixed(2)} s${labels ? ` (${labels.text})` : ''}.`;
    document.body.dataset.runs = String(Number(document.body.dataset.runs ?? 0) + 1);
  }

  async function runNow(from = null) {
    if (task.busy) return; // Ctrl+Enter during a run
    startedBy = from instanceof Element ? from : document.activeElement;
    clearTimeout(timer);
    $('long-run').hidden = true;
    const violations = await check();
    if (violations === null) return;
    if (violations.length) {
      const n = violations.length;
      status.replaceChildren(`Run refused: ${n} invalid value${n === 1 ? '' : 's'} (`, ...fieldLinks(lastExplained), ').');
      return;
    }
    const params = form.read();
    updateLink();
    clearProblems('run');
    performance.clearMarks();
    performance.mark('railvib-run-click');
    const started = performance.now();
    $('progress').value = 0;
    $('progress-text').textContent = 'starting…';
    status.textContent = 'Running…';
    const onProgress = (done) => {
      const elapsed = (performance.now() - started) / 1000;
      $('progress').value = Math.round(done * 100);
      $('progress-text').textContent = `${Math.round(done * 100)} % of simulated time, ${seconds(elapsed)} elapsed${timeLeft(elapsed, done)}`;
    };
    const request = runs.start(params, onProgress);
    await task.run(request, request, showRun, (err) => {
      status.textContent = 'The run failed.';
      showProblem(`The engine stopped the run: ${messageOf(err)}`, 'run');
    }, (err) => messageOf(err) === 'cancelled');
  }

  function cancel() {
    if (!task.cancel()) return;
    // The worker is busy inside wasm: stop it for real; the runs shown stay with theirs.
    runs.cancel();
    if (results.run) {
      staleReason = `Run cancelled: the results below are of the previous run (${scenarioOf(results.run).text}), not of the form.`;
      markStale(form.read());
    }
    status.textContent = 'Run cancelled; its worker was stopped.';
  }

  $('run').addEventListener('click', () => runNow($('run')));
  $('cancel').addEventListener('click', cancel);
  $('params-form').addEventListener('keydown', (e) => {
    if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) runNow(e.target);
  });
  async function copyLink(button) {
    const url = updateLink();
    try {
      await navigator.clipboard.writeText(url);
      status.textContent = 'Link copied.';
    } catch {
      status.textContent = `Copy this link: ${url}`;
    }
    button.dataset.url = url;
  }
  $('copy-link').addEventListener('click', () => copyLink($('copy-link')));
  $('keep-a').addEventListener('click', () => {
    const run = results.run;
    if (!run) return;
    runs.keep(run);
    results.setA(run);
    labels = null;
    $('clear-a').hidden = false;
    const note = $('compare-note');
    note.hidden = false;
    note.textContent = `Run A is kept (${scenarioOf(run).text}): change parameters and run B; the charts then overlay A (wide, light lines) and B (thin lines) around the largest impact, and the card and the tables give A, B and B/A.`;
  });
  $('clear-a').addEventListener('click', () => {
    runs.forget();
    results.setA(null);
    labels = null;
    if (results.run) card.show(results.run, null, null);
    $('clear-a').hidden = true;
    $('compare-note').hidden = true;
  });

  // Presets: the core's list (params::PRESETS), each a parameter tree of the core.
  for (const p of presets()) $('preset').append(el('option', { value: p.name, text: p.label, title: p.description }));
  $('preset').addEventListener('change', async () => {
    const which = $('preset').value;
    if (!which) return;
    const p = presets().find((x) => x.name === which);
    form.load(preset(which));
    $('preset').value = '';
    clearTimeout(timer);
    await check();
    if (!task.busy) status.textContent = `Preset: ${p.label}. ${p.description.replace(/\.$/, '')}.`;
  });

  // A parameter file: the CLI's `defaults` output or a summary.json, read by the core and
  // checked as a link is; it is loaded, never run by itself.
  $('load-params').addEventListener('click', () => $('params-file').click());
  $('params-file').addEventListener('change', async () => {
    const file = $('params-file').files?.[0];
    $('params-file').value = '';
    if (!file) return;
    clearProblems('file');
    let read;
    try {
      read = readParamFile(await file.text());
    } catch (err) {
      showProblem(`${file.name} could not be read as parameters: ${messageOf(err)}. The form is unchanged.`, 'file');
      status.textContent = `${file.name} was not loaded.`;
      return;
    }
    form.load(read.params);
    const violations = await check();
    const what = read.kind === 'summary' ? 'the parameters of a run summary' : 'a parameter file';
    if (violations?.length) {
      showProblem([`${file.name} (${what}) is loaded, but ${violations.length} of its values do not fit (`, ...fieldLinks(lastExplained), '): correct them to run.'], 'file');
    }
    status.textContent = `Loaded ${file.name} (${what}); nothing was run.`;
    $('load-params').focus();
  });

  const downloadName = (what) => `railvib-${scenarioOf(results.run).slug}-${what}`;
  $('download-csv').addEventListener('click', async () => {
    if (!results.run) return;
    status.textContent = 'Writing channels.csv…';
    try {
      download(new Blob([await results.run.channelsCsv()], { type: 'text/csv' }), downloadName('channels.csv'));
      status.textContent = 'channels.csv written (every sample, as railvib run writes it; units in channels.units.csv).';
    } catch (err) {
      showProblem(`channels.csv: ${messageOf(err)}`, 'run');
    }
  });
  $('download-units').addEventListener('click', async () => {
    if (!results.run) return;
    download(new Blob([await results.run.unitsCsv()], { type: 'text/csv' }), downloadName('channels.units.csv'));
  });
  $('download-json').addEventListener('click', () => results.run && download(summaryJson(results.run), downloadName('summary.json')));

  // A shared link: what reads is put in the form; a link that cannot be applied entirely,
  // or whose values do not fit together, opens with the reason and runs nothing.
  let shared = null;
  let ignored = [];
  try {
    shared = decodeHash(location.hash, specs, defaults);
  } catch (err) {
    showProblem(`The link could not be read (${messageOf(err)}); the defaults are shown and nothing was run.`, 'link');
  }
  if (shared) {
    ignored = [...shared.ignored];
    form.load(shared.params);
    ignored.push(...sweep.apply(shared.extras));
    if (shared.extras.view && !VIEWS.includes(shared.extras.view)) {
      ignored.push(`view=${shared.extras.view} (must be one of ${VIEWS.join(', ')})`);
    }
    if (ignored.length) {
      showProblem(`The link could not be applied entirely (${ignored.length} entr${ignored.length === 1 ? 'y' : 'ies'} ignored: ${summarize(ignored)}). What it gave that reads is in the form; nothing was run.`, 'link');
    }
  }
  showView(shared?.extras.view ?? 'run');

  const violations = await check();
  linkReady = true;
  updateLink();
  document.body.dataset.ready = 'true';
  if (!shared || (!shared.applied.length && !sweep.has(shared.extras))) return;
  if (view === 'run' && shared.applied.length && !ignored.length) {
    const unfit = (violations ?? []).filter((v) => v.suggestion == null);
    if (unfit.length) {
      const explained = explainViolations(unfit);
      showProblem(['The link’s values do not fit together (', ...fieldLinks(explained), '): nothing was run; correct the marked fields and run.'], 'link');
    } else if (valid) {
      const duration = form.read().simulation.duration_s;
      if (duration > LONG_RUN_S) {
        const go = el('button', { type: 'button', id: 'long-run-go', class: 'primary', text: `Run ${fmt(duration, 4)} s` });
        const no = el('button', { type: 'button', id: 'long-run-no', text: 'Not now' });
        go.addEventListener('click', () => { $('long-run').hidden = true; runNow($('run')); });
        no.addEventListener('click', () => { $('long-run').hidden = true; $('run').focus(); });
        $('long-run').replaceChildren(el('p', { text: `This link asks for ${fmt(duration, 4)} s of simulated time, a long run (several times its simulated time here). Run it?` }), go, ' ', no);
        $('long-run').hidden = false;
      } else {
        runNow($('run'));
      }
    }
  }
  if (view === 'sweep' && valid && ignored.length === 0) sweep.run(); // only exactly as the link gave it
}

// A link pasted into this tab changes only the hash: open it as if loaded afresh. (The page's
// own link updates use history.replaceState, which fires no hashchange.)
window.addEventListener('hashchange', () => {
  if (/^#v\d/.test(location.hash)) location.reload();
});

// The offline copy (sw.js). Service workers need a secure context (https, or localhost).
if ('serviceWorker' in navigator && window.isSecureContext) {
  navigator.serviceWorker.register('./sw.js').catch((err) => {
    console.warn(`railvib: no offline copy (${messageOf(err)})`);
  });
}

start().catch((err) => {
  status.textContent = 'railvib did not start.';
  showProblem(messageOf(err));
  console.error(err);
});
