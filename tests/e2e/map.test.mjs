// End-to-end tests of a map in the Speed sweep view: a short map on the pool of module
// workers (the depot chart, the heat maps, the tables), its map.csv and map.json against the
// command line's for the same parameters, the link that reproduces it, a refused --vary named
// at its field, cancel, and the sweep table's verdict in view at 1440 px and on a phone with
// a visible scroll bar; the map at phone size; no help text speaks of files or issues. Every test fails on any
// console error, page error or failed request. Maps are short: the `local` rail, 0.3 s runs.
//
// The command line is the native binary: RAILVIB_BIN, else the newer of target/release and
// target/debug.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, open, screenshot, inkFraction, compareDocuments, csvCells, LAPTOP, PHONE } from './browser.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
// wasm takes sin, cos, exp and pow from Rust's libm, the native build from the C library.
const TOLERANCE = 1e-9;

function railvibBinary() {
  if (process.env.RAILVIB_BIN) return process.env.RAILVIB_BIN;
  const built = ['release', 'debug'].map((p) => join(ROOT, 'target', p, 'railvib')).filter((p) => existsSync(p));
  assert.ok(built.length, 'no railvib binary: run `cargo build --release` (or set RAILVIB_BIN)');
  return built.sort((a, b) => statSync(b).mtimeMs - statSync(a).mtimeMs)[0];
}

let browser;
// Scroll bars shown (headless Chromium hides them by default), so that a test can see them.
before(async () => { browser = await launch({ ignoreDefaultArgs: ['--hide-scrollbars'] }); });
after(async () => { await browser?.close(); });

const input = (path) => `.field[data-path="${path}"] :is(input, select)`;
const LINK = '#v1&track.rail_model=local&simulation.duration_s=0.3&view=sweep&sweep.speeds=40%3A80%3A40&sweep.vary=flats.0.length_m%3D0.03%2C0.09';

async function withPage(options, path, body) {
  const session = await open(browser, options, path);
  try {
    await body(session.page);
    assert.deepEqual(session.problems, [], 'console errors, page errors or failed requests');
  } finally {
    await session.close();
  }
}

const waitMaps = (page, n) => page.waitForSelector(`body[data-maps="${n}"]`, { timeout: 180_000 });
const downloadText = async (page, selector) => {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  return readFileSync(await d.path(), 'utf8');
};

test('a map from the form: the depot chart, the heat maps, the tables and a link that reproduces it', async () => {
  let url;
  let csv;
  await withPage({ ...LAPTOP, viewport: { width: 1440, height: 900 } }, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '0.3');
    await page.click('details.group:has(#f-track-rail_model) > summary');
    await page.selectOption(input('track.rail_model'), 'local');
    await page.click('.views [data-view="sweep"]');
    await page.fill('#sweep-speeds', '40:80:40');
    // The fields come from Rust, in the field's own unit (a flat's length in m).
    await page.focus('#sweep-vary-path');
    await page.selectOption('#sweep-vary-path', 'flats.0.length_m');
    assert.equal(await page.textContent('#sweep-vary-unit'), '(m)');
    assert.match(await page.textContent('#sweep-vary-allowed'), /0 to 0\.3 m/);
    // A value outside the field's range is marked at the field, naming it.
    await page.fill('#sweep-vary-values', '0.03,0.5');
    await page.waitForSelector('.vary.invalid');
    assert.match(await page.textContent('#sweep-vary-err'), /vary flats\.0\.length_m \(Length \(0 = from depth\), m\) = 0\.5 m: outside the field's range, 0 to 0\.3 m/);
    await page.click('#sweep-run');
    await page.waitForSelector('#sweep-error:not([hidden])');
    assert.match(await page.textContent('#status'), /^Sweep refused/);
    await page.fill('#sweep-vary-values', '0.03,0.09');
    await page.waitForFunction(() => !document.querySelector('.vary').classList.contains('invalid'));
    const workers = page.workers().length;
    await page.click('#sweep-run');
    await waitMaps(page, 1);
    assert.match(await page.textContent('#status'), /^Map complete: 4 runs \(2 values × 2 speeds\) in [\d.]+ s on \d worker/);
    assert.match(await page.textContent('#sweep-warning'), /The varied size leads: depth from the length, d = L²\/\(16R\)/);
    // The summary: one row per value, its permissible speed and binding limit, each rule.
    const rows = await page.$$eval('#map-summary tbody tr', (r) => r.map((x) => [...x.children].map((c) => c.textContent)));
    assert.deepEqual(rows.map((r) => r[0]), ['30', '90']);
    assert.deepEqual(rows.map((r) => r[1]), ['0.1249', '1.124'], 'the derived depth, L²/(16R) at R = 0.4505 m, in mm');
    for (const r of rows) assert.match(r[2], /^(\d+|none)$/);
    assert.match(await page.textContent('#map-summary thead'), /Flat 1 length \(mm\).*1 \[A\]/);
    // Canada (passenger, more than 50.8 mm, grade A): 30 mm runs on, 90 mm does not.
    const canada = await page.$$eval('#map-summary tbody tr', (r) => r.map((x) => x.children[4].textContent));
    assert.deepEqual(canada, ['no restriction', 'action (no speed)']);
    // The rules, each with its document, confidence and what it assumes.
    const rules = await page.$$eval('#map-rules tbody tr', (r) => r.map((x) => x.dataset.rule));
    assert.ok(rules.includes('ru-pte-155') && rules.includes('us-fra-sa-2023-04'), rules.join());
    assert.match(await page.textContent('#map-rules [data-rule="ru-pte-155"]'), /4·√\(R·d\).*R = 0\.4505 m/);
    for (const id of ['depot', 'heat-force', 'heat-dynamic-factor', 'heat-sperling']) {
      assert.equal(await page.getAttribute(`#map-chart-${id}`, 'data-drawn'), 'true', id);
      assert.ok(await inkFraction(page, `#map-chart-${id}`) > 0.02, `${id} is nearly blank`);
    }
    for (let k = 0; k < 50 && page.workers().length > workers; k++) await page.waitForTimeout(100);
    assert.equal(page.workers().length, workers, 'no pool worker outlives the map');
    await page.locator('[data-chart="map-depot"]').screenshot({ path: 'screenshots/laptop-map-depot.png' });
    await page.locator('[data-chart="map-heat-force"]').screenshot({ path: 'screenshots/laptop-map-heat-force.png' });
    await screenshot(page, 'laptop-map', true);
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('[data-chart="map-depot"] button.svg')]);
    assert.match(readFileSync(await svg.path(), 'utf8'), /^<svg[\s\S]*Permissible speed against flat 1 length[\s\S]*<\/svg>\s*$/);
    csv = await downloadText(page, '#map-download-csv');
    await page.click('#sweep-copy-link');
    await page.waitForSelector('#sweep-copy-link[data-url]');
    url = await page.getAttribute('#sweep-copy-link', 'data-url');
  });
  assert.equal(new URL(url).hash, LINK);
  await withPage(LAPTOP, url, async (page) => {
    await waitMaps(page, 1);
    assert.equal(await page.inputValue('#sweep-vary-path'), 'flats.0.length_m');
    assert.equal(await page.inputValue('#sweep-vary-values'), '0.03,0.09');
    assert.equal(await downloadText(page, '#map-download-csv'), csv, 'the same map, the same CSV');
  });
});

test("the page's map.csv and map.json equal the command line's; the map fits a phone", async () => {
  const dir = mkdtempSync(join(tmpdir(), 'railvib-map-'));
  try {
    let pageCsv;
    let pageJson;
    await withPage(PHONE, LINK, async (page) => {
      await waitMaps(page, 1);
      const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
      assert.ok(overflow <= 0, `the page is ${overflow}px wider than the phone`);
      for (const id of ['depot', 'heat-force', 'heat-dynamic-factor', 'heat-sperling']) {
        assert.equal(await page.getAttribute(`#map-chart-${id}`, 'data-drawn'), 'true', id);
        const box = await page.locator(`#map-chart-${id}`).boundingBox();
        assert.ok(box.x >= 0 && box.x + box.width <= 390 + 1, `${id} is wider than the phone`);
        assert.ok(await inkFraction(page, `#map-chart-${id}`) > 0.02, `${id} is nearly blank on a phone`);
      }
      await page.locator('[data-chart="map-depot"]').screenshot({ path: 'screenshots/phone-map-depot.png' });
      await page.locator('[data-chart="map-heat-force"]').screenshot({ path: 'screenshots/phone-map-heat-force.png' });
      pageCsv = await downloadText(page, '#map-download-csv');
      pageJson = JSON.parse(await downloadText(page, '#map-download-json'));
    });
    // The command line with the parameters and the grid the page's map.json names.
    writeFileSync(join(dir, 'params.json'), JSON.stringify(pageJson.params));
    const vary = pageJson.spec.vary[0];
    execFileSync(railvibBinary(), ['sweep', '--params', join(dir, 'params.json'),
      '--speeds', pageJson.spec.speeds_km_per_h.join(','), '--vary', `${vary.path}=${vary.values.join(',')}`,
      '--out', join(dir, 'out')], { stdio: 'pipe' });
    const cliCsv = readFileSync(join(dir, 'out', 'map.csv'), 'utf8');
    const cliJson = JSON.parse(readFileSync(join(dir, 'out', 'map.json'), 'utf8'));
    const a = csvCells(pageCsv);
    const b = csvCells(cliCsv);
    assert.deepEqual(a[0], b[0], 'the header');
    assert.equal(a.length, b.length, 'one line per value and speed');
    const onCsv = compareDocuments(a, b, TOLERANCE);
    assert.deepEqual(onCsv.mismatches, [], `map.csv; largest relative difference ${onCsv.worst.rel} at ${onCsv.worst.where}`);
    assert.deepEqual(Object.keys(pageJson), Object.keys(cliJson), 'the same keys (one serializer)');
    for (const d of [pageJson, cliJson]) { delete d.run_time_s; delete d.threads; }
    const onJson = compareDocuments(pageJson, cliJson, TOLERANCE);
    assert.deepEqual(onJson.mismatches, [], `map.json; largest relative difference ${onJson.worst.rel} at ${onJson.worst.where}`);
    console.log(`page against command line: largest relative difference ${onCsv.worst.rel.toExponential(2)} in map.csv, ${onJson.worst.rel.toExponential(2)} in map.json`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('a bad vary in a link is named in the notice and nothing runs; cancel stops a map', async () => {
  await withPage(LAPTOP, '#v1&view=sweep&sweep.vary=flats.0.length_m%3D0.02%3A0.05%3A0.02', async (page) => {
    assert.match(await page.textContent('#problems'), /sweep\.vary=flats\.0\.length_m=0\.02:0\.05:0\.02 \(vary flats\.0\.length_m .*not a whole number of 0\.02 m steps; use stop 0\.04 or 0\.06\)/);
    assert.equal(await page.inputValue('#sweep-vary-path'), '', 'the default (no map) is put back');
    assert.equal(await page.getAttribute('body', 'data-maps'), null, 'nothing ran');
  });
  await withPage(LAPTOP, '#v1&view=sweep&sweep.vary=vehicle.nonsense%3D1', async (page) => {
    assert.match(await page.textContent('#problems'), /sweep\.vary=vehicle\.nonsense=1 \(.*not a parameter/);
  });
  await withPage(LAPTOP, '', async (page) => {
    await page.click('.views [data-view="sweep"]');
    await page.fill(input('simulation.duration_s'), '20');
    await page.focus('#sweep-vary-path');
    await page.selectOption('#sweep-vary-path', 'vehicle.body_mass_kg');
    await page.fill('#sweep-vary-values', '30000:50000:10000');
    const before = page.workers().length;
    await page.click('#sweep-run');
    await page.waitForFunction(() => document.querySelector('#sweep-progress').value >= 1, null, { timeout: 60_000 });
    assert.match(await page.textContent('#sweep-progress-text'), /^0 of 48 runs done \(3 values × 16 speeds\)/);
    await page.click('#sweep-cancel');
    assert.match(await page.textContent('#status'), /^Map cancelled/);
    for (let k = 0; k < 50 && page.workers().length > before; k++) await page.waitForTimeout(100);
    assert.equal(page.workers().length, before, 'every pool worker was terminated');
  });
});

/** The verdict column of the sweep table in view, and a visible sideways scroll bar. */
async function verdictInView(page) {
  return page.evaluate(() => {
    const box = document.querySelector('#sweep-results .sweep-table');
    const cell = box.querySelector('tbody tr td.verdict-cell');
    const b = box.getBoundingClientRect();
    const c = cell.getBoundingClientRect();
    return {
      inside: c.left >= b.left - 1 && c.right <= b.right + 1,
      overflows: box.scrollWidth > box.clientWidth,
      bar: box.offsetHeight - box.clientHeight - 2, // less the 1 px borders
      text: cell.textContent,
      afterScroll: (() => {
        box.scrollLeft = box.scrollWidth;
        const d = cell.getBoundingClientRect();
        const inView = d.left >= b.left - 1 && d.right <= b.right + 1;
        box.scrollLeft = 0;
        return inView;
      })(),
    };
  });
}

test('the sweep table keeps its verdict in view with a visible scroll bar, at 1440 px and on a phone; help texts speak plainly', async () => {
  for (const [name, options] of [['laptop-1440', { ...LAPTOP, viewport: { width: 1440, height: 900 } }], ['phone', PHONE]]) {
    await withPage(options, '#v1&track.rail_model=local&simulation.duration_s=0.2&view=sweep&sweep.speeds=40%3A80%3A20&sweep.dynamic_factor_limit=1.5', async (page) => {
      await page.waitForSelector('body[data-sweeps="1"]', { timeout: 120_000 });
      const v = await verdictInView(page);
      assert.ok(v.inside, `${name}: the verdict column is outside the table's visible box`);
      assert.ok(v.afterScroll, `${name}: the verdict column scrolls out of view`);
      assert.match(v.text, /^(yes|no: .+)$/);
      if (v.overflows) assert.ok(v.bar > 0, `${name}: the table scrolls with no visible scroll bar`);
      await page.locator('#sweep-results .sweep-table').screenshot({ path: `screenshots/${name}-sweep-table.png` });
      // No help text of the form or the sweep names a file, an issue or a chosen-by-whom.
      const helps = await page.$$eval('.help', (h) => h.map((x) => x.textContent));
      assert.ok(helps.length > 40, `${helps.length} help texts`);
      for (const h of helps) assert.doesNotMatch(h, /docs\/|\.md\b|\bissue\b|Issue \d|Chosen|Source: Any\./i, h);
    });
  }
});
