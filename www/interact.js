// The thin interaction layer over a chart that Rust drew: a cross-hair with a read-out of
// every plotted curve at the pointer, drag to zoom, double-click to reset. The chart's
// plotting area and data ranges come from the core's drawing function (`drawSeries`,
// `drawSpectrum` return them); the values come from whoever owns the data (the worker that
// keeps the run). Nothing is drawn here but the hair line, the drag band and the read-out.
import { el } from './ui.js';

/** Pointer x (CSS px in the canvas) → data x, by the core's mapping; null outside the plot. */
export function dataX(m, px) {
  if (!m || px < m.left || px > m.right || m.right <= m.left) return null;
  const u = (px - m.left) / (m.right - m.left);
  return m.log_x ? m.x0 * (m.x1 / m.x0) ** u : m.x0 + u * (m.x1 - m.x0);
}

/** Data x → pointer x (CSS px in the canvas). */
export function pixelX(m, x) {
  const u = m.log_x ? Math.log(x / m.x0) / Math.log(m.x1 / m.x0) : (x - m.x0) / (m.x1 - m.x0);
  return m.left + u * (m.right - m.left);
}

/**
 * Makes the chart on `canvas` (inside `box`, positioned) interactive. `opts`: {mapping() ->
 * the last drawn mapping or null, readout(x) -> Promise<{title, rows: [{label, colour, text}]}
 * | null>, onZoom(x0, x1), onReset(), describe: text for screen readers}. Returns {hide()}.
 */
export function interact(box, canvas, opts) {
  const hair = el('div', { class: 'hair', hidden: true, 'aria-hidden': 'true' });
  const band = el('div', { class: 'band', hidden: true, 'aria-hidden': 'true' });
  const read = el('div', { class: 'readout', hidden: true, 'aria-live': 'off' });
  box.append(hair, band, read);
  canvas.style.touchAction = 'pan-y';
  let drag = null; // {x, id}
  let asked = 0;
  let pending = null;

  const local = (e) => {
    const r = canvas.getBoundingClientRect();
    return e.clientX - r.left;
  };

  function hide() {
    hair.hidden = true;
    read.hidden = true;
    box.dataset.readout = '';
  }

  async function show(px) {
    const m = opts.mapping();
    const x = dataX(m, px);
    if (x === null) { hide(); return; }
    hair.hidden = false;
    hair.style.left = `${px}px`;
    hair.style.top = `${m.top}px`;
    hair.style.height = `${m.bottom - m.top}px`;
    // One question in flight; the latest position wins.
    pending = px;
    if (asked) return;
    asked = 1;
    try {
      while (pending !== null) {
        const at = pending;
        pending = null;
        const answer = await opts.readout(dataX(opts.mapping(), at));
        if (answer && !hair.hidden) render(answer, at);
      }
    } catch {
      hide();
    } finally {
      asked = 0;
    }
  }

  function render(answer, px) {
    read.replaceChildren(el('div', { class: 'readout-title', text: answer.title }),
      ...answer.rows.map((r) => el('div', { class: 'readout-row' },
        el('span', { class: 'swatch', style: `background:${r.colour}` }), `${r.label}: `, el('b', { text: r.text }))));
    read.hidden = false;
    const m = opts.mapping();
    const w = box.clientWidth;
    const right = px > (m.left + m.right) / 2;
    read.style.left = right ? '' : `${px + 12}px`;
    read.style.right = right ? `${w - px + 12}px` : '';
    read.style.top = `${m.top + 4}px`;
    box.dataset.readout = answer.title;
  }

  canvas.addEventListener('pointerdown', (e) => {
    if (e.button !== 0) return;
    drag = { x: local(e), id: e.pointerId, moved: false };
  });
  canvas.addEventListener('pointermove', (e) => {
    const px = local(e);
    if (drag && drag.id === e.pointerId) {
      if (Math.abs(px - drag.x) > 4) {
        drag.moved = true;
        if (!canvas.hasPointerCapture(e.pointerId)) canvas.setPointerCapture(e.pointerId);
        const m = opts.mapping();
        if (m) {
          const [a, b] = [drag.x, px].map((p) => Math.min(Math.max(p, m.left), m.right)).sort((u, v) => u - v);
          band.hidden = false;
          band.style.left = `${a}px`;
          band.style.width = `${b - a}px`;
          band.style.top = `${m.top}px`;
          band.style.height = `${m.bottom - m.top}px`;
        }
      }
    }
    if (e.pointerType === 'mouse' || drag) show(px);
  });
  const end = (e) => {
    if (!drag || drag.id !== e.pointerId) return;
    const d = drag;
    drag = null;
    band.hidden = true;
    const px = local(e);
    const m = opts.mapping();
    if (d.moved && m) {
      const xs = [dataX(m, Math.max(Math.min(d.x, px), m.left)), dataX(m, Math.min(Math.max(d.x, px), m.right))];
      if (xs[0] !== null && xs[1] !== null && xs[1] > xs[0]) opts.onZoom(xs[0], xs[1]);
    } else {
      show(px); // a tap reads the values there
    }
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', (e) => { if (drag?.id === e.pointerId) { drag = null; band.hidden = true; } });
  canvas.addEventListener('pointerleave', (e) => { if (e.pointerType === 'mouse' && !drag) hide(); });
  canvas.addEventListener('dblclick', () => { hide(); opts.onReset(); });
  return { hide };
}
