// End-to-end tests of the page as an instrument, at laptop and phone sizes: the results card
// first (its position and the time from Run to it are printed), compare A/B, the spectrum
// view, the cross-hair read-out and drag-zoom, the time window's validation, parameter files,
// links that follow the form and long links that ask first, exports named by the scenario,
// tap targets and the footer's links. Every test fails on any console error, page error or
// failed request. Screenshots: screenshots/{laptop,phone}-{card,compare,spectrum}.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { launch, open, screenshot, inkFraction, LAPTOP, PHONE, BASE_URL } from './browser.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

const field = (path) => `.field[data-path="${path}"]`;
const input = (path) => `${field(path)} :is(input, select)`;
const SIZES = [['laptop', LAPTOP], ['phone', PHONE]];

async function withPage(options, path, body) {
  const session = await open(browser, options, path);
  try {
    await body(session.page, session);
    assert.deepEqual(session.problems, [], 'console errors, page errors or failed requests');
  } finally {
    await session.close();
  }
}

/** Sets the run's duration (opening the form on a phone if it is folded), then runs. */
async function run(page, n = 1) {
  await page.evaluate(() => { document.querySelector('#params-box').open = true; });
  await page.click('#run');
  await page.waitForSelector(`body[data-runs="${n}"]`, { timeout: 90_000 });
}

async function setDuration(page, s) {
  await page.evaluate(() => { document.querySelector('#params-box').open = true; });
  await page.fill(input('simulation.duration_s'), s);
}

for (const [size, options] of SIZES) {
  test(`${size}: the results card comes first, with the answers in kN and the limits read`, async () => {
    await withPage(options, '', async (page) => {
      await setDuration(page, '1');
      await run(page);
      const card = await page.evaluate(() => {
        const c = document.querySelector('#result-card');
        const r = c.getBoundingClientRect();
        const order = (a, b) => Boolean(document.querySelector(a).compareDocumentPosition(document.querySelector(b)) & Node.DOCUMENT_POSITION_FOLLOWING);
        const m = (name) => performance.getEntriesByName(name)[0]?.startTime;
        return {
          top: Math.round(r.top + scrollY),
          cardBeforeCharts: order('#result-card', '#charts-run'),
          paramsOpen: document.querySelector('#params-box').open,
          paramsBeforeCard: order('#params-box', '#result-card'),
          runToCard: m('railvib-card') - m('railvib-run-click'),
          runToDrawn: m('railvib-drawn') - m('railvib-run-click'),
        };
      });
      const engine = await page.evaluate(() => Number(document.querySelector('#run-info').textContent.match(/Run time ([\d.]+) s/)[1]));
      console.log(`${size}: results card at ${card.top} px from the top; Run to card ${card.runToCard.toFixed(0)} ms, to the charts in view ${card.runToDrawn.toFixed(0)} ms, engine ${(engine * 1e3).toFixed(0)} ms`);
      assert.ok(card.cardBeforeCharts, 'the card comes before the charts');
      if (size === 'phone') {
        // The parameters come first, folded after a run so that the answers follow at once.
        assert.ok(card.paramsBeforeCard, 'parameters before results on a phone');
        assert.equal(card.paramsOpen, false, 'parameters folded after the run');
        assert.ok(card.top < 1200, `card at ${card.top} px`);
      } else {
        assert.ok(card.top < 400, `card at ${card.top} px`);
      }
      const figures = await page.$$eval('#card-figures .figure', (f) => Object.fromEntries(f.map((x) => [x.dataset.key, x.innerText])));
      assert.deepEqual(Object.keys(figures), ['force', 'dynamic_factor', 'wheelset_accel', 'bogie_accel', 'body_accel', 'sperling', 'comfort', 'contact_loss']);
      assert.match(figures.force, /Peak wheel–rail force\s+[\d.]+ kN\s+wheelset 1, left.*static load [\d.]+ kN/is);
      assert.match(figures.dynamic_factor, /Dynamic factor\s+\d\.\d+/);
      assert.match(figures.sperling, /Wz\s+\d\.\d+\s+(very good|good|satisfactory|acceptable|not acceptable|.*) \(Table 2\)/i);
      assert.match(figures.comfort, /EN 12299 comfort class/);
      assert.match(figures.contact_loss, /Contact loss\s+(no|yes, [\d.]+ m?s)/);
      // Peak force / static load is the dynamic factor (both from the core, rounded).
      const [peak, stat] = figures.force.match(/[\d.]+(?= kN)/g).map(Number);
      const factor = Number(figures.dynamic_factor.match(/\d+\.\d+/)[0]);
      assert.ok(Math.abs(peak / stat - factor) < 0.02 * factor, `${peak}/${stat} vs ${factor}`);
      assert.match(await page.textContent('#card-sentence'), /^At 80 km\/h .*(permit|hold)/);
      assert.ok((await page.$$('#card-sources li')).length >= 1, 'the limits with their sources');
      // A figure links to its chart.
      await page.click('#card-figures .figure[data-key="force"]');
      assert.equal(await page.evaluate(() => document.activeElement.id), 'fig-contact');
      await page.locator('#result-card').scrollIntoViewIfNeeded();
      await screenshot(page, `${size}-card`);
    });
  });

  test(`${size}: compare A/B labels both runs and opens on the impact`, async () => {
    await withPage(options, '', async (page) => {
      await setDuration(page, '0.4');
      await run(page);
      await page.click('#keep-a');
      await page.evaluate(() => { document.querySelector('#params-box').open = true; });
      await page.fill(input('simulation.speed_km_per_h'), '120');
      await page.fill(input('flats.0.depth_m'), '2');
      await page.waitForSelector('#result-card.stale');
      await run(page, 2);
      assert.equal(await page.textContent('#compare-labels'), 'A: 80 km/h, 1 mm · B: 120 km/h, 2 mm');
      assert.match(await page.textContent('#ab-legend'), /A: 80 km\/h, 1 mm.*B: 120 km\/h, 2 mm/);
      assert.match(await page.textContent('#card-figures .figure[data-key="force"]'), /A: [\d.]+ kN/);
      // A run cancelled leaves the results marked as older than the form.
      await page.locator('#fig-contact').scrollIntoViewIfNeeded();
      await page.waitForSelector('#chart-contact[data-drawn="true"]');
      if (size === 'phone') {
        // Tables wider than the phone scroll inside their box; the page itself does not.
        const overflow = await page.evaluate(() => document.documentElement.scrollWidth - innerWidth);
        assert.ok(overflow <= 0, `page ${overflow} px wider than the phone`);
        const box = await page.$eval('#table-channels', (t) => ({ scroll: t.parentElement.scrollWidth > t.parentElement.clientWidth, overflowX: getComputedStyle(t.parentElement).overflowX }));
        assert.ok(box.scroll && box.overflowX === 'auto', JSON.stringify(box));
      }
      // The overlay opens on the largest impacts of A and B together.
      const win = await page.$eval('#chart-contact', (c) => c.dataset.window.split(',').map(Number));
      assert.ok(win[1] - win[0] < 0.4 && win[1] - win[0] > 0.1, `window ${win}`);
      await screenshot(page, `${size}-compare`);
      await page.locator('#result-card').screenshot({ path: `screenshots/${size}-compare-card.png` });
      await setDuration(page, '20');
      await page.click('#run');
      await page.waitForFunction(() => document.querySelector('#progress').value >= 1, null, { timeout: 30_000 });
      await page.click('#cancel');
      assert.match(await page.textContent('#stale-note'), /Run cancelled/);
    });
  });

  test(`${size}: the spectrum view draws a channel's PSD with the ride weightings`, async () => {
    await withPage(options, '', async (page) => {
      await setDuration(page, '2');
      await run(page);
      await page.locator('#fig-spectrum').scrollIntoViewIfNeeded();
      await page.waitForSelector('#chart-spectrum[data-drawn="true"]');
      assert.ok(await inkFraction(page, '#chart-spectrum') > 0.01);
      assert.match(await page.textContent('#spectrum-info'), /Welch PSD of \d+ samples .* Hann segments? of [\d.]+ s, 50 % overlap/);
      await page.selectOption('#spectrum-channel', 'wheelset1.accel_z');
      await page.selectOption('#spectrum-kind', 'amplitude');
      await page.waitForFunction(() => /^Amplitude spectrum/.test(document.querySelector('#spectrum-info').textContent));
      await screenshot(page, `${size}-spectrum`);
      const [png] = await Promise.all([page.waitForEvent('download'), page.click('#fig-spectrum button.png')]);
      assert.match(png.suggestedFilename(), /^railvib-spectrum-wheelset1-accel_z-amplitude-80kmh-1mm-fe-even\.png$/);
      const [svg] = await Promise.all([page.waitForEvent('download'), page.click('#fig-spectrum button.svg')]);
      assert.equal(svg.suggestedFilename(), 'railvib-spectrum-wheelset1-accel_z-amplitude-80kmh-1mm-fe-even.svg');
      const text = await readFile(await svg.path(), 'utf8');
      assert.match(text, /Sperling B\(f\)/);
      assert.match(text, /EN 12299 Wb/);
    });
  });
}

test('the cross-hair reads every curve, a drag zooms all charts, a double-click resets', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await setDuration(page, '0.5');
    await run(page);
    const canvas = page.locator('#chart-contact');
    await canvas.scrollIntoViewIfNeeded();
    await page.waitForSelector('#chart-contact[data-drawn="true"]');
    const box = await canvas.boundingBox();
    const y = box.y + box.height / 2;
    await page.mouse.move(box.x + box.width * 0.5, y);
    await page.waitForSelector('#fig-contact .readout:not([hidden])');
    const read = await page.textContent('#fig-contact .readout');
    assert.match(read, /^t = 0\.2\d* s/);
    assert.match(read, /w1_left force: [\d.]+ kN/);
    assert.match(read, /w1_right force: [\d.]+ kN/);
    // Drag from 30 % to 60 % of the width: every chart shows that window.
    await page.mouse.move(box.x + box.width * 0.3, y);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.45, y, { steps: 4 });
    await page.mouse.move(box.x + box.width * 0.6, y, { steps: 4 });
    await page.mouse.up();
    await page.waitForFunction(() => Number(document.querySelector('#window-t0').value) > 0.05);
    const [t0, t1] = await page.evaluate(() => [Number(document.querySelector('#window-t0').value), Number(document.querySelector('#window-t1').value)]);
    assert.ok(t0 > 0.08 && t0 < 0.2 && t1 > 0.22 && t1 < 0.35, `${t0}–${t1}`);
    await page.waitForFunction(([a, b]) => {
      const w = (document.querySelector('#chart-contact').dataset.window ?? '').split(',').map(Number);
      return Math.abs(w[0] - a) < 1e-5 && Math.abs(w[1] - b) < 1e-5;
    }, [t0, t1]);
    await screenshot(page, 'laptop-crosshair');
    await page.mouse.dblclick(box.x + box.width * 0.5, y);
    await page.waitForFunction(() => document.querySelector('#chart-contact').dataset.window === '0,0.5');
    // A window that cannot be shown is refused with its reason; the charts keep theirs.
    // The start set without an event (as if typed while the end is being typed), so that no
    // valid intermediate window (0.4 to 0.5) is applied on the way.
    await page.$eval('#window-t0', (el) => { el.value = '0.4'; });
    await page.fill('#window-t1', '0.2');
    await page.press('#window-t1', 'Enter');
    await page.waitForSelector('#window-err:not([hidden])');
    assert.match(await page.textContent('#window-err'), /must end after its start/);
    await page.fill('#window-t1', '');
    await page.press('#window-t1', 'Enter');
    assert.match(await page.textContent('#window-err'), /end is not a number/);
    assert.equal(await page.$eval('#chart-contact', (c) => c.dataset.window), '0,0.5');
  });
});

test('a parameter file is loaded (never run), a bad one refused with its reason', async () => {
  let summary;
  await withPage(LAPTOP, '', async (page) => {
    await setDuration(page, '0.2');
    await page.fill(input('simulation.speed_km_per_h'), '95');
    await run(page);
    const [json] = await Promise.all([page.waitForEvent('download'), page.click('#download-json')]);
    summary = await readFile(await json.path(), 'utf8');
  });
  await withPage(LAPTOP, '', async (page) => {
    await page.setInputFiles('#params-file', { name: 'summary.json', mimeType: 'application/json', buffer: Buffer.from(summary) });
    await page.waitForFunction(() => /^Loaded summary\.json/.test(document.querySelector('#status').textContent));
    assert.match(await page.textContent('#status'), /nothing was run/);
    assert.equal(await page.inputValue(input('simulation.speed_km_per_h')), '95');
    assert.equal(await page.inputValue(input('simulation.duration_s')), '0.2');
    assert.match(new URL(page.url()).hash, /simulation\.speed_km_per_h=95/, 'the URL follows the form');
    assert.equal(await page.getAttribute('body', 'data-runs'), null);
    const tree = JSON.parse(summary).params;
    tree.vehicle.body_mass_kg = 5;
    await page.setInputFiles('#params-file', { name: 'p.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(tree)) });
    await page.waitForFunction(() => /p\.json .* is loaded, but 1 of its values/.test(document.querySelector('#problems').textContent));
    assert.match(await page.textContent('#problems'), /Car body mass/);
    await page.setInputFiles('#params-file', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"vehicle": 3') });
    await page.waitForFunction(() => /bad\.json could not be read as parameters: .*The form is unchanged/.test(document.querySelector('#problems').textContent));
  });
});

test('the URL follows the form; a long run from a link asks first', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.fill(input('simulation.speed_km_per_h'), '110');
    await page.waitForFunction(() => location.hash.includes('simulation.speed_km_per_h=110'));
    assert.equal(await page.getAttribute('body', 'data-runs'), null, 'editing runs nothing');
  });
  await withPage(LAPTOP, '#v1&simulation.duration_s=30', async (page) => {
    await page.waitForSelector('#long-run:not([hidden])');
    assert.match(await page.textContent('#long-run'), /asks for 30 s of simulated time/);
    assert.notEqual(await page.getAttribute('body', 'data-running'), 'true');
    await page.click('#long-run-no');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'run');
    assert.equal(await page.getAttribute('body', 'data-runs'), null);
  });
});

test('phone: 44 px tap targets, the footer links to the docs, the paper and the source', async () => {
  await withPage(PHONE, '', async (page) => {
    const small = await page.$$eval('button:not([hidden]), select, .field input:not([type="file"]), .views button', (els) => els
      .filter((e) => e.offsetParent !== null)
      .map((e) => ({ what: e.id || e.textContent.trim().slice(0, 30) || e.outerHTML.slice(0, 60), h: e.getBoundingClientRect().height }))
      .filter((x) => x.h < 43.5));
    assert.deepEqual(small, []);
    const links = await page.$$eval('#about a', (a) => a.map((x) => x.getAttribute('href')));
    assert.ok(links.includes('https://doi.org/10.20858/tp.2019.14.3.3'), links.join());
    for (const href of links.filter((h) => h.startsWith('pkg/'))) {
      const status = await page.evaluate(async (u) => { const r = await fetch(u); await r.arrayBuffer(); return r.status; }, new URL(href, BASE_URL).href);
      assert.equal(status, 200, href);
    }
  });
});

test("the paper's model from the preset list runs with its warnings as a notice on the card", async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.selectOption('#preset', 'paper');
    await page.waitForFunction(() => /^Preset: /.test(document.querySelector('#status').textContent));
    await setDuration(page, '0.2');
    await run(page);
    // The equivalent-dip flat of 1 mm × 20 mm cannot be cut into a round wheel: the core
    // accepts it with a warning, and the card shows it beside the figures.
    await page.waitForSelector('#card-warnings');
    assert.match(await page.textContent('#card-warnings h3'), /^Warnings? of this run$/);
    const warnings = await page.$$eval('#card-warnings li', (l) => l.map((x) => x.textContent));
    assert.ok(warnings.length >= 1 && warnings.every((w) => w.length > 20), warnings.join(' | '));
    const doc = await Promise.all([page.waitForEvent('download'), page.click('#download-json')])
      .then(async ([d]) => JSON.parse(await readFile(await d.path(), 'utf8')));
    assert.deepEqual(warnings, doc.warnings, 'the same warnings as summary.json');
    assert.match(await page.textContent('#card-title'), /paper-zone|equivalent/);
    await page.locator('#result-card').screenshot({ path: 'screenshots/laptop-card-warnings.png' });
  });
});

test('a link of 20 000 unknown keys names five and counts the rest; 1e300 is not echoed in 300 digits', async () => {
  const keys = Array.from({ length: 20_000 }, (_, i) => `x${i}=1`).join('&');
  await withPage(LAPTOP, `#v1&${keys}`, async (page) => {
    const notice = await page.textContent('#problems');
    assert.match(notice, /20000 entries ignored: .*; and 19995 more\)/);
    assert.ok(notice.length < 1500, `notice of ${notice.length} characters`);
    assert.match(notice, /nothing was run/);
    await page.fill(input('vehicle.body_mass_kg'), '1e300');
    await page.waitForSelector(`${field('vehicle.body_mass_kg')}.invalid`);
    const error = await page.textContent(`${field('vehicle.body_mass_kg')} .error`);
    assert.match(error, /\(is 1e\+?300 kg\)$/);
    // A depth typed in mm is told back in mm, without a binary echo (0.022525000000000003).
    await page.fill(input('flats.0.depth_m'), '22.525');
    await page.waitForSelector(`${field('flats.0.depth_m')}.invalid`);
    assert.match(await page.textContent(`${field('flats.0.depth_m')} .error`), /\(is 22\.525 mm\)$/);
  });
});

test('a link whose time step conflicts with the output rate keeps its values, says why and runs nothing', async () => {
  // 5 kHz output needs a step of at most 0.2 ms: 0.5 ms cannot be applied as given.
  await withPage(LAPTOP, '#v1&simulation.time_step_s=0.0005&simulation.output_rate_hz=5000&simulation.duration_s=0.2', async (page) => {
    assert.equal(await page.inputValue(input('simulation.time_step_s')), '0.0005', 'not reset to the defaults');
    await page.waitForSelector('.field.invalid');
    const problems = await page.textContent('#problems');
    const status = await page.textContent('#status');
    assert.match(`${problems} ${status}`, /Time step|Output rate/);
    await page.waitForTimeout(1000);
    assert.equal(await page.getAttribute('body', 'data-runs'), null, 'nothing run, neither the link nor the defaults');
    assert.notEqual(await page.getAttribute('body', 'data-running'), 'true');
  });
});
