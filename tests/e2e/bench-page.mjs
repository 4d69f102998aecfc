// The page's own costs around the engine, in headless Chromium: for a run of DURATION s
// (default the reference case, 10 s, `fe`, german-low), the time from the Run click to the
// results drawn (the results card and the charts in view; `body[data-runs]` is set once they
// are) minus the engine time (`run_time_s` of the run's summary, measured in the worker
// around `simulate`), best of RUNS; then the memory after the last run:
//   - the main thread's JS heap (CDP Runtime.getHeapUsage after HeapProfiler.collectGarbage);
//   - performance.measureUserAgentSpecificMemory(): every JS heap, ArrayBuffer and wasm
//     memory of the page and its workers, by context. It needs a cross-origin isolated page,
//     so this script serves ROOT (default www/) itself with COOP/COEP headers.
//   node tests/e2e/bench-page.mjs [ROOT]     (env DURATION, RUNS, PAGE_JS=old for a page
//                                            without the results card, e.g. an older build)
import { createServer } from 'node:http';
import { createReadStream } from 'node:fs';
import { stat } from 'node:fs/promises';
import { extname, join, resolve } from 'node:path';
import { launch, LAPTOP } from './browser.mjs';

const root = resolve(process.argv[2] ?? 'www');
const duration = process.env.DURATION ?? '10';
const runs = Number(process.env.RUNS ?? 3);
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.wasm': 'application/wasm' };

const server = createServer(async (req, res) => {
  const path = join(root, decodeURIComponent(new URL(req.url, 'http://x').pathname));
  const file = (await stat(path).catch(() => null))?.isDirectory() ? join(path, 'index.html') : path;
  if (!(await stat(file).catch(() => null))) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, {
    'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream',
    'Cross-Origin-Opener-Policy': 'same-origin',
    'Cross-Origin-Embedder-Policy': 'require-corp',
    'Cache-Control': 'no-store',
  });
  createReadStream(file).pipe(res);
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const base = `http://127.0.0.1:${server.address().port}/`;

const mb = (b) => `${(b / 2 ** 20).toFixed(1)} MB`;
const browser = await launch();
try {
  const context = await browser.newContext(LAPTOP);
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(base);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 60_000 });
  if (!(await page.evaluate(() => crossOriginIsolated))) throw new Error('the page is not cross-origin isolated');
  await page.fill('#f-simulation-duration_s', duration);
  await page.click('details.group:has(#f-irregularity-kind) > summary');
  await page.selectOption('#f-irregularity-kind', 'german-low');
  await page.waitForTimeout(300);
  const overheads = [];
  for (let k = 1; k <= runs; k++) {
    const wall = await page.evaluate((n) => new Promise((done) => {
      const start = performance.now();
      new MutationObserver((_, obs) => {
        if (document.body.dataset.runs === String(n)) { obs.disconnect(); done((performance.now() - start) / 1000); }
      }).observe(document.body, { attributes: true });
      document.querySelector('#run').click();
    }), k);
    const engine = await page.evaluate(() => {
      const info = document.querySelector('#run-info')?.textContent ?? '';
      return Number(info.match(/Run time ([\d.]+) s/)?.[1]);
    });
    const card = await page.evaluate(() => {
      const c = document.querySelector('#result-card');
      return c ? Math.round(c.getBoundingClientRect().top + window.scrollY) : null;
    });
    overheads.push(wall - engine);
    console.log(`run ${k} (${duration} s simulated): click to results drawn ${wall.toFixed(3)} s, engine ${engine.toFixed(3)} s: page ${(wall - engine).toFixed(3)} s${card === null ? '' : `; results card at ${card} px from the top`}`);
  }
  console.log(`best page time around the engine of ${runs}: ${Math.min(...overheads).toFixed(3)} s (goal <= 0.3 s)`);

  const cdp = await context.newCDPSession(page);
  await cdp.send('HeapProfiler.collectGarbage');
  const heap = await cdp.send('Runtime.getHeapUsage');
  console.log(`main thread JS heap (CDP Runtime.getHeapUsage, after a GC): used ${mb(heap.usedSize)}, total ${mb(heap.totalSize)}${heap.backingStorageSize == null ? '' : `, ArrayBuffer backing stores ${mb(heap.backingStorageSize)}`}`);
  const all = await page.evaluate(async () => {
    const m = await performance.measureUserAgentSpecificMemory();
    const by = {};
    for (const b of m.breakdown) {
      const scope = b.attribution.map((a) => a.scope).join('+') || 'unattributed';
      const key = `${scope} ${b.types.join('+') || 'other'}`;
      by[key] = (by[key] ?? 0) + b.bytes;
    }
    return { bytes: m.bytes, by };
  });
  console.log(`measureUserAgentSpecificMemory: ${mb(all.bytes)} in all`);
  for (const [k, v] of Object.entries(all.by).sort((a, b) => b[1] - a[1])) if (v > 2 ** 18) console.log(`  ${k}: ${mb(v)}`);
  if (errors.length) throw new Error(errors.join('\n'));
} finally {
  await browser.close();
  server.close();
}
