// End-to-end tests of the Validation view: the shipped study (www/validation/study.json) as
// tables without running anything, from the view button and from a link — every comparison
// three ways (the paper, railvib with the paper's assumptions, railvib's full model) with the
// agreement summary at the top; the shortened study run in this browser's workers with
// progress, fresh tables and the figures in the style of the paper's Figs. 5-11, the paper's
// model beside the full model; cancel stops every study worker. Every test fails on any
// console error, page error or failed request.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, open, screenshot, inkFraction, PHONE } from './browser.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

const LAPTOP = { viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 };

async function withPage(options, path, body) {
  const session = await open(browser, options, path);
  try {
    await body(session.page);
    assert.deepEqual(session.problems, [], 'console errors, page errors or failed requests');
  } finally {
    await session.close();
  }
}

const studyWorkers = (page) => page.workers().filter((w) => w.url().includes('role=study'));

async function until(what, predicate, timeout = 10_000) {
  const end = Date.now() + timeout;
  while (!(await predicate())) {
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

const ALL_CASES = ['even', 'rough', 'even-local', 'rough-sensitivity', 'paper', 'paper-rough', 'paper-local',
  'paper-fe', 'paper-rough-fe', 'paper-haversine', 'paper-rough-haversine'];

/** The agreement summary at the top: one line per column of railvib's values, each counting
 * the numeric comparisons within x1.5 and x2 of the paper. */
async function assertSummary(page) {
  const lines = await page.$$eval('#study-summary li', (l) => l.map((x) => x.textContent));
  assert.ok(lines.length >= 2, lines.join(' | '));
  assert.match(lines[0], /^railvib with the paper's assumptions \(presets paper, paper-rough, paper-local\): \d+ of the 25 numeric comparisons within ×1\.5 of the paper, \d+ within ×2\.$/);
  assert.match(lines[1], /^railvib's full model: \d+ of the 25 numeric comparisons within ×1\.5 of the paper, \d+ within ×2\.$/);
  // At the top: before the first table.
  const before = await page.$eval('#study-summary', (u) => Boolean(u.compareDocumentPosition(document.querySelector('#study-cases')) & Node.DOCUMENT_POSITION_FOLLOWING));
  assert.ok(before, 'the summary comes before the tables');
}

/** The shipped tables: a row per item of the paper and per analytical check, three values a
 * row (the paper's, the paper's model's, the full model's). */
async function assertShippedTables(page) {
  await page.waitForSelector('#view-validation[data-source="shipped"] #study-items tbody tr');
  assert.equal(await page.isVisible('#view-validation'), true);
  assert.equal(await page.isVisible('#view-run'), false);
  for (const key of ['ws1.even.peak_z', 'ws2.fe_over_local', 'bogie1.even.peak_z', 'body.rough.sperling', 'body.sperling_factor']) {
    assert.equal(await page.locator(`#study-items tr[data-key="${key}"]`).count(), 1, key);
  }
  assert.ok(await page.locator('#study-items tbody tr').count() >= 30);
  const head = await page.$$eval('#study-items thead th', (c) => c.map((x) => x.textContent));
  assert.equal(head[3], 'paper');
  assert.equal(head[5], 'railvib, paper\'s model');
  assert.equal(head[7], 'railvib, full model');
  assert.match(head[9], /paper's model → full model/);
  const ws1 = await page.$eval('#study-items tr[data-key="ws1.even.peak_z"]', (r) => [...r.cells].map((c) => c.textContent));
  assert.match(ws1[1], /Wheelset 1 peak vertical acceleration, even track/);
  assert.equal(ws1[3], '240', 'the paper\'s value');
  assert.ok(Number(ws1[5]) > 50 && Number(ws1[6]) > 0, `the paper's model: ${ws1.join(' | ')}`);
  assert.ok(Number(ws1[7]) > 50 && Number(ws1[8]) > 0, `the full model: ${ws1.join(' | ')}`);
  assert.match(ws1[9], /rail × [\d.]+ .*; flat × [\d.]+/, 'what each assumption does');
  assert.deepEqual(await page.$$eval('#study-cases tbody tr', (r) => r.map((x) => x.dataset.key)), ALL_CASES);
  assert.ok(await page.locator('#study-checks tbody tr').count() >= 9);
  assert.match(await page.textContent('#study-checks'), /Winkler beam/);
  assert.match(await page.textContent('#study-checks caption'), /Analytical checks/);
  assert.ok(await page.locator('#study-items th[scope="row"]').count() >= 30, 'row headers');
  assert.ok(await page.locator('#study-items th[scope="col"]').count() >= 12, 'column headers');
  assert.match(await page.textContent('#study-source'), /shipped with this page — full study \(10 s runs/);
  await assertSummary(page);
  assert.equal(await page.isHidden('#problems'), true, await page.textContent('#problems'));
}

test('the view opens from its button with the shipped tables, nothing run', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.click('.views [data-view="validation"]');
    await assertShippedTables(page);
    assert.match(page.url(), /view=validation/);
    assert.equal(studyWorkers(page).length, 0, 'nothing runs');
    await screenshot(page, 'laptop-validation');
    await screenshot(page, 'laptop-validation-full', true);
  });
});

test('a link opens the view with the shipped tables, and the page fits a phone', async () => {
  await withPage(PHONE, '#v1&view=validation', async (page) => {
    await assertShippedTables(page);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `page is ${overflow}px wider than the phone`);
    // The wide tables scroll inside their own box.
    const box = await page.$eval('#study-items', (t) => ({ table: t.scrollWidth, box: t.parentElement.clientWidth }));
    assert.ok(box.table > box.box, 'the items table scrolls sideways');
    await screenshot(page, 'phone-validation');
    await page.locator('#study-checks').scrollIntoViewIfNeeded();
    await screenshot(page, 'phone-validation-checks');
  });
});

test('the shortened study runs in this browser with progress, new tables and the figures', async () => {
  await withPage({ ...LAPTOP, deviceScaleFactor: 2 }, '#v1&view=validation', async (page) => {
    await assertShippedTables(page);
    await page.check('#study-shortened');
    const started = Date.now();
    await page.click('#study-run');
    await page.waitForSelector('#study-progress-box:not([hidden])');
    await page.waitForFunction(() => /of \d+ done .*elapsed/.test(document.querySelector('#study-progress-text').textContent));
    assert.ok(studyWorkers(page).length >= 1, 'study workers started');
    await page.waitForSelector('#view-validation[data-study-runs="1"]', { timeout: 180_000 });
    const seconds = (Date.now() - started) / 1000;
    console.log(`# shortened study in the browser: ${seconds.toFixed(1)} s; ${await page.textContent('#study-status')}`);
    assert.match(await page.textContent('#study-source'), /run in this browser just now — shortened study \(1\.5 s runs\)/);
    assert.match(await page.textContent('.study-intro'), /shortened study/);
    assert.deepEqual(await page.$$eval('#study-cases tbody tr', (r) => r.map((x) => x.dataset.key)),
      ALL_CASES.filter((c) => c !== 'rough-sensitivity'));
    await assertSummary(page);
    assert.ok(await page.locator('#study-items tbody tr').count() >= 30);
    assert.ok(await page.locator('#study-checks tbody tr').count() >= 9);
    assert.match(await page.textContent('#study-tables'), /Wall time of the study: [\d.]+ s\./);
    assert.equal(await page.isHidden('#study-progress-box'), true);
    await until('the study workers to stop', async () => studyWorkers(page).length === 0);
    const canvases = await page.$$eval('#study-figures canvas', (c) => c.map((x) => x.id));
    assert.ok(canvases.length >= 40, canvases.join());
    // Every panel twice: the paper's model beside the full model, in one row.
    for (const id of ['chart-fig5a', 'chart-fig5a-paper', 'chart-fig5b', 'chart-fig6a', 'chart-fig6b-paper', 'chart-fig8d', 'chart-fig10b', 'chart-fig11a', 'chart-fig11a-paper']) {
      assert.ok(canvases.includes(id), id);
      assert.equal(await page.getAttribute(`#${id}`, 'data-drawn'), 'true', id);
      const size = await page.$eval(`#${id}`, (c) => ({ w: c.width, cw: c.clientWidth }));
      assert.equal(size.w, size.cw * 2, `${id} at devicePixelRatio`);
      assert.ok(await inkFraction(page, `#${id}`) > 0.01, `${id} is nearly blank`);
    }
    assert.deepEqual(await page.$$eval('[data-pair="fig5a"] .panel', (p) => p.map((x) => x.dataset.model)), ['paper', 'full']);
    const beside = await page.$$eval('[data-pair="fig5a"] .panel', (p) => p.map((x) => x.getBoundingClientRect().top));
    assert.equal(beside[0], beside[1], 'on a laptop the two panels of a pair are side by side');
    assert.match(await page.textContent('[data-panel="fig6b-paper"] .legend'), /paper-zone rail/);
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('[data-panel="fig5a"] button.svg')]);
    assert.equal(svg.suggestedFilename(), 'railvib-fig5a.svg');
    await page.locator('[data-figure="fig5"]').scrollIntoViewIfNeeded();
    await screenshot(page, 'laptop-validation-figures');
    await page.locator('[data-figure="fig5"]').screenshot({ path: 'screenshots/laptop-validation-fig5.png' });
    await page.locator('[data-figure="fig11"]').screenshot({ path: 'screenshots/laptop-validation-fig11.png' });
  });
});

test('the figures fit a phone', async () => {
  await withPage(PHONE, '#v1&view=validation', async (page) => {
    await assertShippedTables(page);
    await page.check('#study-shortened');
    await page.click('#study-run');
    await page.waitForSelector('#view-validation[data-study-runs="1"]', { timeout: 180_000 });
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `page is ${overflow}px wider than the phone`);
    assert.equal(await page.getAttribute('#chart-fig7d', 'data-drawn'), 'true');
    await page.locator('[data-figure="fig5"]').scrollIntoViewIfNeeded();
    await screenshot(page, 'phone-validation-figures');
  });
});

test('cancel stops every study worker and keeps the shipped tables', async () => {
  await withPage(LAPTOP, '#v1&view=validation', async (page) => {
    await assertShippedTables(page);
    const before = page.workers().length;
    await page.click('#study-run');
    await page.waitForFunction(() => document.querySelector('#study-progress').value >= 1, null, { timeout: 60_000 });
    assert.ok(studyWorkers(page).length >= 1);
    await screenshot(page, 'laptop-validation-running');
    await page.click('#study-cancel');
    assert.match(await page.textContent('#study-status'), /cancelled/);
    await until('the study workers to stop', async () => studyWorkers(page).length === 0);
    assert.equal(page.workers().length, before, 'only the page\'s own worker is left');
    assert.equal(await page.isDisabled('#study-run'), false);
    assert.equal(await page.getAttribute('#view-validation', 'data-source'), 'shipped');
    assert.equal(await page.getAttribute('#view-validation', 'data-study-runs'), null);
  });
});
