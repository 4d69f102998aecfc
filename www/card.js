// The results card, first thing after a run: the answers an engineer looks for (peak
// wheel–rail force with its dynamic factor and wheel, peak accelerations of the wheelsets,
// bogies and body, Sperling's index with its Table 2 class, the EN 12299 class, contact
// loss), the run's warnings as a visible notice, its quality figures where the report has
// them, and one sentence that reads the result against the limits of the speed sweep, with
// their sources. Every figure and sentence is the core's (`sweep::read_run` through the
// worker's `info().reading`); each figure links to the chart or table that shows it.
import { el, fmt } from './ui.js';

const target = (chart) => (chart === 'comfort' ? 'table-comfort' : `fig-${chart}`);

/** A value of the report's `quality` block as text, whatever its shape. */
function qualityText(v) {
  if (v === null || v === undefined) return '–';
  if (typeof v === 'number') return fmt(v, 4);
  if (typeof v === 'string' || typeof v === 'boolean') return String(v);
  if (Array.isArray(v)) return v.map(qualityText).join(', ');
  return Object.entries(v).map(([k, x]) => `${k.replaceAll('_', ' ')} ${qualityText(x)}`).join('; ');
}

/** Creates the card in `container`; returns {show(run, kept, labels), stale(text), clear()}. */
export function createCard(container) {
  const card = el('section', { id: 'result-card', class: 'card', 'aria-labelledby': 'card-title', tabindex: '-1', hidden: true });
  const staleNote = el('p', { class: 'stale-note', id: 'stale-note', role: 'status', hidden: true });
  container.append(card);

  function jump(e, id) {
    const node = document.getElementById(id);
    if (!node) return;
    e.preventDefault();
    node.scrollIntoView({ block: 'start' });
    node.focus({ preventScroll: true });
  }

  function show(run, kept, labels) {
    const info = run.info;
    const r = info.reading;
    const aFigures = new Map((kept?.info.reading?.figures ?? []).map((f) => [f.key, f]));
    const heading = el('h2', { id: 'card-title' },
      kept ? `Result of run B — ${labels.b.replace(/^B: /, '')}` : `Result — ${r?.scenario.text ?? 'this run'}`);
    const parts = [heading, staleNote];
    if (kept) parts.push(el('p', { class: 'note compare-labels', id: 'compare-labels', text: labels.text }));
    if (!r) {
      parts.push(el('p', { class: 'error', text: `This run could not be read against the limits: ${info.reading_error}` }));
    } else {
      parts.push(el('p', { class: `verdict ${r.within_limits ? 'within' : 'beyond'}`, id: 'card-sentence', text: r.sentence }));
      const figures = el('ul', { class: 'figures', id: 'card-figures' });
      for (const f of r.figures) {
        const link = el('a', { href: `#${target(f.chart)}`, class: 'figure', 'data-key': f.key },
          el('span', { class: 'label', text: f.label }),
          el('span', { class: 'value', text: f.text }),
          el('span', { class: 'detail', text: f.detail }),
          kept && aFigures.has(f.key) ? el('span', { class: 'a-value', text: `A: ${aFigures.get(f.key).text}` }) : null);
        link.addEventListener('click', (e) => jump(e, target(f.chart)));
        figures.append(el('li', {}, link));
      }
      parts.push(figures);
    }
    const warnings = r?.warnings ?? info.summary.warnings ?? [];
    if (warnings.length) {
      parts.push(el('div', { class: 'warnings', id: 'card-warnings', role: 'note', 'aria-labelledby': 'card-warnings-title' },
        el('h3', { id: 'card-warnings-title', text: `Warning${warnings.length === 1 ? '' : 's'} of this run` }),
        el('ul', {}, ...warnings.map((w) => el('li', { text: w })))));
    }
    // The report's quality figures, when it has them (their keys are the report's own).
    const quality = info.summary.quality;
    if (quality && typeof quality === 'object' && Object.keys(quality).length) {
      parts.push(el('div', { class: 'quality', id: 'card-quality' }, el('h3', { text: 'Quality of the run' }),
        el('ul', {}, ...Object.entries(quality).map(([k, v]) => el('li', {}, el('b', { text: `${k.replaceAll('_', ' ')}: ` }), qualityText(v))))));
    }
    if (r?.limits.length) {
      parts.push(el('details', { class: 'sources', id: 'card-sources' },
        el('summary', { text: 'The limits of the speed sweep and their sources' }),
        el('ul', {}, ...r.limits.map((l) => el('li', {},
          el('b', { text: `${l.label} ${l.limit_value}` }), ` (this run: ${l.value}, ${l.holds ? 'holds' : 'exceeded'}): ${l.source}.`)))));
    }
    card.replaceChildren(...parts);
    card.hidden = false;
    stale(null);
  }

  /** Marks the card as showing an older run than the form (`text` says why); null: current. */
  function stale(text) {
    card.classList.toggle('stale', Boolean(text));
    staleNote.hidden = !text;
    staleNote.textContent = text ?? '';
  }

  return { show, stale, element: card };
}
