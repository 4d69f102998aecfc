// Small DOM helpers shared by the views: elements, number and time formatting for display,
// the estimate of the time left, downloads, the SVG/PNG export buttons of a chart (the PNG
// is the SVG drawn by the core, legend and all, rasterised), tables that scroll sideways
// inside a visible box, a link that jumps to a form field, and the redraw of charts when
// their box changes width. Nothing here computes results: the numbers shown are the core's.

/** Creates an element with attributes (`class`, `text`, others verbatim; null, undefined and
 * false are left out, true is an empty attribute) and children (falsy ones skipped). */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (k === 'class') node.className = v;
    else if (k === 'text') node.textContent = v;
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children) if (c) node.append(c);
  return node;
}

/** A number for a table cell: `digits` significant digits, '–' when there is none. */
export const fmt = (x, digits = 4) => (Number.isFinite(x) ? String(Number(x.toPrecision(digits))) : '–');

/** A duration in seconds as text: `1.5 s`. */
export const seconds = (s) => `${s.toFixed(1)} s`;

/**
 * The text of the estimated time left, `, about 3.2 s left`, from the time elapsed (s) and the
 * fraction done; empty while the fraction is at most `minFraction` or the work is done.
 */
export function timeLeft(elapsed, fraction, minFraction = 0) {
  if (!(fraction > minFraction) || fraction >= 1) return '';
  return `, about ${seconds((elapsed * (1 - fraction)) / fraction)} left`;
}

/** Offers `blob` as a download named `name`. */
export function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = el('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/**
 * The PNG of an SVG document of `width` × `height` CSS pixels, rasterised at `scale` device
 * pixels per CSS pixel (the screen's density, at least 2): a Promise of a Blob.
 */
export function svgToPng(text, width, height, scale = Math.max(2, devicePixelRatio || 1)) {
  return new Promise((resolve, reject) => {
    const url = URL.createObjectURL(new Blob([text], { type: 'image/svg+xml' }));
    const img = new Image();
    img.onload = () => {
      const c = document.createElement('canvas');
      c.width = Math.round(width * scale);
      c.height = Math.round(height * scale);
      const ctx = c.getContext('2d');
      ctx.fillStyle = '#fff';
      ctx.fillRect(0, 0, c.width, c.height);
      ctx.drawImage(img, 0, 0, c.width, c.height);
      URL.revokeObjectURL(url);
      c.toBlob((b) => (b ? resolve(b) : reject(new Error('the PNG could not be made'))), 'image/png');
    };
    img.onerror = () => { URL.revokeObjectURL(url); reject(new Error('the SVG could not be drawn as PNG')); };
    img.src = url;
  });
}

/**
 * The export buttons of a chart: "Download SVG PNG". `svg(width, height)` returns the SVG
 * text drawn by the core at the canvas's size (with its legend); the PNG is that SVG
 * rasterised, so it carries the legend too. Files are named `railvib-<name>.svg|png`, `name`
 * a string or a function called at each click (a name that says the scenario, so that a
 * second export does not overwrite the first); a failure goes to `onError(text)`.
 */
export function exportButtons(canvas, name, svg, onError, fallback = [800, 320]) {
  const svgButton = el('button', { type: 'button', class: 'svg', text: 'SVG' });
  const pngButton = el('button', { type: 'button', class: 'png', text: 'PNG' });
  const nameOf = () => (typeof name === 'function' ? name() : name);
  const size = () => [canvas.clientWidth || fallback[0], canvas.clientHeight || fallback[1]];
  // `svg(w, h)` may return a promise (a chart not drawn yet asks for its curves first).
  svgButton.addEventListener('click', async () => {
    try {
      const text = await svg(...size());
      download(new Blob([text], { type: 'image/svg+xml' }), `railvib-${nameOf()}.svg`);
    } catch (err) {
      onError(err.message ?? String(err));
    }
  });
  pngButton.addEventListener('click', async () => {
    const file = `railvib-${nameOf()}.png`;
    try {
      const [w, h] = size();
      download(await svgToPng(await svg(w, h), w, h), file);
    } catch (err) {
      // The canvas as drawn (without the SVG's legend) rather than nothing.
      canvas.toBlob((b) => b && download(b, file), 'image/png');
      onError(`${err.message ?? err}; the PNG is the chart as drawn`);
    }
  });
  return el('span', { class: 'exports' }, el('span', { text: 'Download ' }), svgButton, pngButton);
}

/**
 * `table` inside a box that scrolls sideways where the table is wider than the screen, with
 * a visible scroll bar; the box is focusable (keyboard scrolling) and named `label`.
 */
export function tableScroll(table, label) {
  return el('div', { class: 'table-scroll', tabindex: '0', role: 'region', 'aria-label': label }, table);
}

/** `x` with `digits` significant digits and a unit: `286.6 kN`; '–' when there is none. */
export const fmtUnit = (x, unit, digits = 4) => (Number.isFinite(x) ? `${fmt(x, digits)}${unit ? ` ${unit}` : ''}` : '–');

/**
 * Calls `draw()` in the next animation frame whenever `element` changes width (rotation,
 * window resize, zoom, a view shown again), while `when()` holds. Returns the scheduling
 * function, for other triggers.
 */
export function redrawOnResize(element, draw, when = () => true) {
  let pending = 0;
  const redraw = () => {
    cancelAnimationFrame(pending);
    pending = requestAnimationFrame(draw);
  };
  if (typeof ResizeObserver === 'function') {
    let width = element.clientWidth;
    new ResizeObserver(() => {
      if (element.clientWidth !== width && when()) {
        width = element.clientWidth;
        redraw();
      }
    }).observe(element);
  } else {
    window.addEventListener('resize', redraw);
  }
  return redraw;
}

/**
 * The one task of a view at a time (a run, a sweep, a study). `run(token, promise, onResult,
 * onError, isCancel)` marks the view running (`setRunning(true)`), awaits `promise` and hands
 * its value to `onResult`, or its error to `onError` unless `isCancel(err)`; either only while
 * the task is still the current one (a cancelled or replaced task's answer is dropped).
 * `cancel()` forgets the current task and returns its token (null when idle), for the view
 * to stop it.
 */
export function singleTask(setRunning) {
  let current = null;
  return {
    get busy() { return current !== null; },
    async run(token, promise, onResult, onError, isCancel = () => false) {
      current = token;
      setRunning(true);
      try {
        const value = await promise;
        if (current === token) await onResult(value);
      } catch (err) {
        if (current === token && !isCancel(err)) onError(err);
      } finally {
        if (current === token) { current = null; setRunning(false); }
      }
    },
    cancel() {
      const token = current;
      if (token === null) return null;
      current = null;
      setRunning(false);
      return token;
    },
  };
}
