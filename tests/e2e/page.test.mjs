// End-to-end tests of the page served from www/, in headless Chromium. Every test fails on
// any console error, page error or failed request.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, open, screenshot, inkFraction, LAPTOP, PHONE, SCREENSHOTS } from './browser.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

const field = (path) => `.field[data-path="${path}"]`;
const input = (path) => `${field(path)} :is(input, select)`;

/** Runs `body` on a freshly opened page, then requires that nothing went wrong on it. */
async function withPage(options, body) {
  const session = await open(browser, options);
  try {
    await body(session.page);
    assert.deepEqual(session.problems, [], 'console errors, page errors or failed requests');
  } finally {
    await session.close();
  }
}

test('the form is generated from the specs with the Table 1 defaults', async () => {
  await withPage(LAPTOP, async (page) => {
    // Table 1 of Steišūnas, Bureika & Gorbunov (2019).
    assert.equal(await page.inputValue(input('vehicle.body_mass_kg')), '38000');
    assert.equal(await page.inputValue(input('vehicle.body_pitch_inertia_kg_m2')), '2310000');
    assert.equal(await page.inputValue(input('suspension.primary_damping_n_s_per_m')), '13052');
    assert.equal(await page.inputValue(input('vehicle.wheel_radius_m')), '0.4505');
    // A flat's depth is entered in mm (the tree stays in SI: 0.001 m).
    assert.equal(await page.inputValue(input('flats.0.depth_m')), '1');
    assert.match(await page.textContent(`${field('flats.0.depth_m')} label`), /\(mm\)/);
    assert.equal(await page.inputValue(input('track.rail_model')), 'fe');
    const label = await page.textContent(`${field('vehicle.body_mass_kg')} label`);
    assert.match(label, /Car body mass\s*\(kg\)/);
    const help = await page.textContent(`${field('vehicle.body_mass_kg')} .help`);
    assert.match(help, /Source: Table 1 \(Mk\)/);
    assert.match(help, /from 1000 kg to 200000 kg/);
    assert.equal(await page.getAttribute(input('vehicle.body_mass_kg'), 'min'), '1000');
    const groups = await page.$$eval('details.group > summary', (s) => s.map((x) => x.textContent));
    assert.ok(groups.includes('Vehicle masses and inertias') && groups.includes('Wheel flats'), groups.join());
    assert.match(await page.textContent('#status'), /parameters valid/);
    await screenshot(page, 'laptop');
  });
});

test('the flat-profile chart is drawn crisply from the core', async () => {
  await withPage({ ...LAPTOP, deviceScaleFactor: 2 }, async (page) => {
    const canvas = '#chart-flat-profile';
    await page.waitForSelector(`${canvas}[data-drawn="true"]`);
    const size = await page.$eval(canvas, (c) => ({ w: c.width, h: c.height, cw: c.clientWidth, ch: c.clientHeight }));
    assert.equal(size.w, size.cw * 2, 'backing store at devicePixelRatio');
    assert.equal(size.h, size.ch * 2);
    const ink = await inkFraction(page, canvas);
    assert.ok(ink > 0.01, `chart is nearly blank (${ink})`);
    // The default 1 mm haversine flat on R = 0.4505 m: L = 4·√(R·d) = 84.90 mm (Wu & Thompson).
    const rows = await page.$$eval('.summary tbody tr', (r) => r.map((x) => x.innerText.split('\t')));
    assert.equal(rows.length, 1);
    assert.deepEqual(rows[0].slice(0, 4), ['Wheelset 1, left', '1', '84.9', '180']);
    assert.deepEqual(rows[0].length, 4);
    assert.match(await page.textContent('ul.how li'), /^Wheelset 1, left: depth .* given; length 84\.9 mm/,
      'says how the core obtained the length');
  });
});

test('an invalid value is marked at its field with the reason from Rust', async () => {
  await withPage(LAPTOP, async (page) => {
    await page.fill(input('vehicle.body_mass_kg'), '5');
    await page.waitForSelector(`${field('vehicle.body_mass_kg')}.invalid`);
    const error = await page.textContent(`${field('vehicle.body_mass_kg')} .error`);
    assert.equal(error, 'must be between 1000 and 200000 kg (is 5 kg)');
    assert.equal(await page.getAttribute(input('vehicle.body_mass_kg'), 'aria-invalid'), 'true');
    assert.match(await page.textContent('#status'), /^1 invalid value/);
    assert.ok(await page.$eval('[data-chart="flat-profile"]', (f) => f.classList.contains('stale')));

    await page.fill(input('flats.0.wheelset'), '2.5');
    await page.waitForSelector(`${field('flats.0.wheelset')}.invalid`);
    assert.match(await page.textContent(`${field('flats.0.wheelset')} .error`), /must be a whole number between 1 and 4/);

    await page.fill(input('vehicle.body_mass_kg'), '');
    await page.waitForFunction((sel) => document.querySelector(sel).textContent.includes('must be a number'),
      `${field('vehicle.body_mass_kg')} .error`);

    // A cross-field check: the wheelsets of a bogie must not reach past the pivots.
    await page.fill(input('vehicle.body_mass_kg'), '38000');
    await page.fill(input('flats.0.wheelset'), '1');
    await page.fill(input('vehicle.bogie_pivot_half_distance_m'), '2');
    await page.fill(input('vehicle.wheelset_half_distance_m'), '2.5');
    await page.waitForSelector(`${field('vehicle.wheelset_half_distance_m')}.invalid`);
    assert.match(await page.textContent(`${field('vehicle.wheelset_half_distance_m')} .error`), /bogies would overlap/);
    assert.equal(await page.$$eval('.field.invalid', (f) => f.length), 1);
    await screenshot(page, 'laptop-invalid');

    await page.fill(input('vehicle.wheelset_half_distance_m'), '1.25');
    await page.fill(input('vehicle.bogie_pivot_half_distance_m'), '8.5');
    await page.waitForFunction(() => document.querySelectorAll('.field.invalid').length === 0);
    await page.waitForFunction(() => !document.querySelector('[data-chart="flat-profile"]').classList.contains('stale'));
  });
});

test('flats can be added, moved to another wheel and removed', async () => {
  await withPage(LAPTOP, async (page) => {
    await page.click('button.add');
    await page.waitForSelector(field('flats.1.depth_m'));
    assert.equal(await page.inputValue(input('flats.1.depth_m')), '1', 'a new flat takes the spec defaults (mm)');
    await page.fill(input('flats.1.wheelset'), '3');
    await page.selectOption(input('flats.1.side'), 'right');
    await page.fill(input('flats.1.depth_m'), '2');
    await page.waitForFunction(() => document.querySelectorAll('.summary tbody tr').length === 2
      && document.querySelector('.summary tbody').innerText.includes('Wheelset 3, right'));
    const rows = await page.$$eval('.summary tbody tr', (r) => r.map((x) => x.innerText.split('\t')));
    // 2 mm: L = 4·√(0.4505 · 0.002) = 120.1 mm.
    assert.deepEqual(rows[1].slice(0, 4), ['Wheelset 3, right', '2', '120.1', '180']);
    await page.locator('#view-run').screenshot({ path: `${SCREENSHOTS}/laptop-two-flats.png` });
    await page.click('.item[data-index="0"] button.remove');
    await page.waitForFunction(() => document.querySelectorAll('.summary tbody tr').length === 1);
    assert.equal(await page.inputValue(input('flats.0.wheelset')), '3');
  });
});

test('the page fits a phone', async () => {
  await withPage(PHONE, async (page) => {
    await page.waitForSelector('#chart-flat-profile[data-drawn="true"]');
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `page is ${overflow}px wider than the phone`);
    const size = await page.$eval('#chart-flat-profile', (c) => ({ w: c.width, cw: c.clientWidth }));
    assert.equal(size.w, size.cw * 3);
    assert.ok(await inkFraction(page, '#chart-flat-profile') > 0.01);
    await screenshot(page, 'phone');
    const flats = page.locator('details.group', { has: page.locator('.items') });
    await flats.scrollIntoViewIfNeeded();
    await flats.screenshot({ path: `${SCREENSHOTS}/phone-flats.png` });
  });
});
