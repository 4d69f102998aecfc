// The spectrum view: the amplitude spectrum or the Welch PSD of any channel over the charts'
// time window, computed in the worker that keeps the run (the core's `analysis::spectrum`,
// reduced to a logarithmic frequency axis there), drawn by the core with plotters on log axes
// with Sperling's B(f) and EN 12299's Wb over it; a cross-hair read-out and SVG/PNG exports
// like the other charts. A kept run "A" is drawn wide and light under "B".
import { drawSpectrum, spectrumSvg } from './pkg/railvib.js';
import { el, fmt, exportButtons, redrawOnResize } from './ui.js';
import { interact } from './interact.js';
import { A_STYLE, B_STYLE, colour, short } from './results.js';

const KINDS = [['psd', 'Power spectral density (Welch)'], ['amplitude', 'Amplitude spectrum']];

/**
 * Builds the view into `container`. `deps`: {results (its run, kept and window), onError,
 * title(), name()}. Returns {update()}.
 */
export function createSpectrum(container, deps) {
  const channel = el('select', { id: 'spectrum-channel' });
  const kind = el('select', { id: 'spectrum-kind' }, ...KINDS.map(([v, t]) => el('option', { value: v, text: t })));
  const weights = el('input', { type: 'checkbox', id: 'spectrum-weightings', checked: true });
  const canvas = el('canvas', { id: 'chart-spectrum', role: 'img', 'aria-label': 'Spectrum of the chosen channel' });
  const plot = el('div', { class: 'plot' }, canvas);
  const info = el('p', { class: 'note', id: 'spectrum-info' });
  let series = [];
  let mapping = null;
  let unit = '';
  let dirty = true;
  let seq = 0;
  const layout = () => ({
    title: `${KINDS.find((k) => k[0] === kind.value)[1]} of ${short(channel.value)} — ${deps.title()}`,
    y_label: kind.value === 'psd' ? `PSD (${unit})` : `Amplitude (${unit})`,
    weightings: weights.checked,
  });
  const exports = exportButtons(canvas, () => `spectrum-${channel.value.replaceAll('.', '-')}-${kind.value}-${deps.name()}`,
    async (w, h) => {
      if (dirty || !series.length) await draw(true); // not drawn yet (out of view)
      return spectrumSvg(w, h, { ...layout(), legend: true }, series);
    }, (t) => deps.onError(`Spectrum: ${t}`));
  const figure = el('figure', { class: 'chart', 'data-chart': 'spectrum', id: 'fig-spectrum', tabindex: '-1' }, plot, info,
    el('div', { class: 'chart-tools' },
      el('div', { class: 'spectrum-controls' },
        el('label', { for: 'spectrum-channel', text: 'Channel' }), channel,
        el('label', { for: 'spectrum-kind', text: 'Spectrum' }), kind,
        el('span', { class: 'pick' }, weights, el('label', { for: 'spectrum-weightings', text: 'Ride weightings (right axis)' }))),
      exports));
  container.append(el('h2', { class: 'sub', id: 'spectrum-title', text: 'Spectrum of a channel' }),
    el('p', { class: 'note', text: 'Over the time window of the charts above; both axes logarithmic. Sperling’s weighting B(f) (vertical, filter form) and EN 12299’s Wb are drawn dashed on the right axis: a ride index weighs the spectrum by them.' }),
    figure);

  let names = [];
  function options(run) {
    if (names.join() === run.info.names.join()) return;
    names = run.info.names;
    const before = channel.value || 'body.accel_z';
    channel.replaceChildren(...names.map((n) => el('option', { value: n, text: n })));
    channel.value = names.includes(before) ? before : names[0];
  }

  const visible = () => {
    const r = canvas.getBoundingClientRect();
    return r.width > 0 && r.bottom > -300 && r.top < innerHeight + 300;
  };

  async function draw(force = false) {
    const { run, window: w } = deps.results;
    const kept = deps.results.kept !== run ? deps.results.kept : null;
    if (!run) return;
    if (!force && !visible()) { dirty = true; return; }
    dirty = false;
    const mine = ++seq;
    const request = { kind: kind.value, t0: w.t0, t1: w.t1, columns: Math.max(50, Math.round(canvas.clientWidth * (devicePixelRatio || 1))) };
    try {
      const [b, a] = await Promise.all([run.spectrum(channel.value, request),
        kept && kept.info.names.includes(channel.value) ? kept.spectrum(channel.value, request) : null]);
      if (mine !== seq) return;
      unit = b.unit;
      series = [];
      if (a) series.push({ label: `${short(channel.value)} (A)`, colour: colour(0), ...A_STYLE, x: a.frequency_hz, y: a.values });
      series.push({ label: `${short(channel.value)}${a ? ' (B)' : ''}`, colour: colour(0), ...(a ? B_STYLE : {}), x: b.frequency_hz, y: b.values });
      mapping = drawSpectrum(canvas, layout(), series);
      canvas.dataset.drawn = 'true';
      info.textContent = kind.value === 'psd'
        ? `Welch PSD of ${b.samples} samples (${fmt(b.t0, 5)}–${fmt(b.t1, 5)} s): ${b.segments} Hann segment${b.segments === 1 ? '' : 's'} of ${fmt(b.segment_s, 4)} s, 50 % overlap, resolution ${fmt(b.resolution_hz, 3)} Hz.`
        : `Amplitude spectrum of ${b.samples} samples (${fmt(b.t0, 5)}–${fmt(b.t1, 5)} s), Hann window, resolution ${fmt(b.resolution_hz, 3)} Hz.`;
    } catch (err) {
      if (mine === seq) deps.onError(`Spectrum: ${err.message ?? err}`);
    }
  }

  /** The drawn value of each curve nearest frequency f (the curves are the envelope drawn). */
  function readout(f) {
    if (f === null || !series.length) return Promise.resolve(null);
    const rows = series.map((s) => {
      let best = 0;
      for (let i = 1; i < s.x.length; i++) if (Math.abs(Math.log(s.x[i] / f)) < Math.abs(Math.log(s.x[best] / f))) best = i;
      return { label: s.label, colour: s.colour, text: `${fmt(s.y[best], 4)} ${unit}`, f: s.x[best] };
    });
    return Promise.resolve({ title: `f = ${fmt(rows.at(-1).f, 4)} Hz`, rows });
  }
  interact(plot, canvas, { mapping: () => mapping, readout, onZoom: () => {}, onReset: () => {} });

  for (const c of [channel, kind, weights]) c.addEventListener('change', () => draw());
  if (typeof IntersectionObserver === 'function') {
    new IntersectionObserver((entries) => { if (entries.some((e) => e.isIntersecting) && dirty) draw(); }, { rootMargin: '300px 0px' }).observe(figure);
  }
  redrawOnResize(figure, () => deps.results.run && draw());

  return {
    update() {
      const { run } = deps.results;
      if (!run) return;
      options(run);
      dirty = true;
      draw();
    },
  };
}
