// A map of sweeps through the page's pool of module workers in headless Chromium: opens a
// map link with SETS (path=value), SPEEDS and VARY, prints the wall time to the drawn result
// and the pool size, and compares the page's map.csv and map.json with the command line's in
// NATIVE_DIR; saves the depot chart's SVG to DEPOT_SVG if set. Used by pkg-scripts/bench-map.sh.
import { readFile, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { launch, open, compareDocuments, csvCells, LAPTOP } from './browser.mjs';

const speeds = process.env.SPEEDS ?? '10:160:10';
const vary = process.env.VARY ?? 'flats.0.length_m=0.02:0.12:0.02';
const sets = (process.env.SETS ?? '').split(/\s+/).filter(Boolean);
const native = process.env.NATIVE_DIR;
// The link carries the settings and the Speed sweep view, so the page starts the map as soon
// as it is loaded (as a shared map link does).
const hash = ['#v1', ...sets.map((s) => s.split('=').map(encodeURIComponent).join('=')), 'view=sweep',
  `sweep.speeds=${encodeURIComponent(speeds)}`, `sweep.vary=${encodeURIComponent(vary)}`].join('&');

const browser = await launch();
try {
  const start = Date.now();
  const session = await open(browser, LAPTOP, hash);
  const { page } = session;
  await page.waitForSelector('body[data-maps="1"]', { timeout: 3_600_000 });
  await page.waitForSelector('#map-chart-depot[data-drawn="true"]');
  const wall = (Date.now() - start) / 1000;
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  const workers = await page.getAttribute('body', 'data-sweep-workers');
  const pool = (await page.textContent('#status')).match(/in ([\d.]+) s on/)[1];
  console.log(`chromium map ${vary} × ${speeds}: wall ${wall.toFixed(2)} s from opening the page to the drawn depot chart; the pool's own time ${pool} s on ${workers} module worker(s) (navigator.hardwareConcurrency ${cores})`);
  console.log(`chromium: ${await page.textContent('#map-verdict')}`);
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#map-download-csv')]);
  const [json] = await Promise.all([page.waitForEvent('download'), page.click('#map-download-json')]);
  if (native) {
    // Bit-for-bit equality is not expected: the wasm build takes sin, cos, exp and pow from
    // Rust's libm, the native one from the C library.
    const TOLERANCE = 1e-6;
    const browserCsv = csvCells(await readFile(await csv.path(), 'utf8'));
    const nativeCsv = csvCells(await readFile(join(native, 'map.csv'), 'utf8'));
    const doc = async (path) => { const d = JSON.parse(await readFile(path, 'utf8')); delete d.run_time_s; delete d.threads; return d; };
    const onCsv = compareDocuments(browserCsv, nativeCsv, TOLERANCE);
    const onJson = compareDocuments(await doc(await json.path()), await doc(join(native, 'map.json')), TOLERANCE);
    const mismatches = [...onCsv.mismatches.map((m) => `map.csv${m}`), ...onJson.mismatches.map((m) => `map.json${m}`)];
    const worst = onCsv.worst.rel >= onJson.worst.rel
      ? { ...onCsv.worst, where: `map.csv${onCsv.worst.where}` }
      : { ...onJson.worst, where: `map.json${onJson.worst.where}` };
    console.log(`map.csv and map.json against the command line's: ${mismatches.length ? `${mismatches.length} DIFFERENCE(S)` : 'the same'} (labels, flags and verdicts equal, numbers within ${TOLERANCE} relative); the largest relative difference ${worst.rel.toExponential(2)} at ${worst.where}${worst.rel ? ` (browser ${worst.a}, native ${worst.b})` : ''}`);
    for (const m of mismatches.slice(0, 10)) console.log(`  ${m}`);
    if (mismatches.length) process.exitCode = 1;
  }
  await page.locator('[data-chart="map-depot"]').screenshot({ path: 'screenshots/bench-map-depot.png' });
  // The depot chart as SVG (the page's own download), where DEPOT_SVG names a file.
  if (process.env.DEPOT_SVG) {
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('[data-chart="map-depot"] button.svg')]);
    await writeFile(process.env.DEPOT_SVG, await readFile(await svg.path()));
    console.log(`the depot chart: ${process.env.DEPOT_SVG}`);
  }
  if (session.problems.length) throw new Error(session.problems.join('\n'));
  await session.close();
} finally {
  await browser.close();
}
