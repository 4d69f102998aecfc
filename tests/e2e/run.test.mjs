// End-to-end tests of runs: the worker, the result charts and tables, cancel, the shared
// link, compare and the downloads. Every test fails on any console error, page error or
// failed request. Runs are kept short (0.3 s of simulated time).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { launch, open, screenshot, inkFraction, LAPTOP, PHONE } from './browser.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

const field = (path) => `.field[data-path="${path}"]`;
const input = (path) => `${field(path)} :is(input, select)`;

async function withPage(options, path, body) {
  const session = await open(browser, options, path);
  try {
    await body(session.page, session);
    assert.deepEqual(session.problems, [], 'console errors, page errors or failed requests');
  } finally {
    await session.close();
  }
}

/** Clicks Run and waits for run number `n` to complete. */
async function run(page, n = 1) {
  await page.click('#run');
  await page.waitForSelector(`body[data-runs="${n}"]`, { timeout: 60_000 });
}

const tableRow = (page, channel) => page.$eval(`tr[data-channel="${channel}"]`, (r) => r.innerText.split('\t'));

test('a short run completes in the worker and draws charts and the summary', async () => {
  await withPage({ ...LAPTOP, deviceScaleFactor: 2 }, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '0.3');
    await run(page);
    assert.match(await page.textContent('#status'), /^Run complete: 0\.3 s simulated/);
    for (const id of ['wheelset-z', 'wheelset-roll', 'bogie-z', 'bogie-roll', 'bogie-pitch', 'body-z', 'contact', 'irregularity', 'sperling']) {
      const sel = `#chart-${id}`;
      // A chart asks for its curves (and is drawn) when it comes into view.
      await page.locator(sel).scrollIntoViewIfNeeded();
      await page.waitForSelector(`${sel}[data-drawn="true"]`);
      assert.equal(await page.getAttribute(sel, 'data-drawn'), 'true', id);
      const size = await page.$eval(sel, (c) => ({ w: c.width, cw: c.clientWidth }));
      assert.equal(size.w, size.cw * 2, `${id} at devicePixelRatio`);
      assert.ok(await inkFraction(page, sel) > 0.01, `${id} is nearly blank`);
    }
    // The default 1 mm flat on wheelset 1 strikes: the left contact force peaks far above the
    // static wheel load (Table 1: about 61.6 kN).
    // Shown in kN (the files stay in N).
    const contact = await tableRow(page, 'contact.w1_left.force');
    assert.equal(contact[1], 'kN');
    assert.ok(Number(contact[2]) > 80, contact.join());
    const loads = await page.$$eval('table.loads tbody tr', (r) => r.map((x) => x.innerText.split('\t')));
    assert.equal(loads.length, 8);
    assert.ok(Math.abs(Number(loads[0][1]) - 61.6) < 2, loads[0].join());
    // Table 1: M_body·g/(4k_s) = 155.3 mm, (M_body + 2M_bogie)·g/(8k_p) = 48.16 mm.
    assert.match(await page.textContent('#static-deflection'), /Primary.*48\.16 mm.*Secondary.*155\.3 mm/s);
    assert.equal(await page.$$eval('table.modes tbody tr', (r) => r.length), 9);
    assert.equal(await page.$$eval('table.sperling tbody tr', (r) => r.length), 3);
    assert.match(await page.textContent('table.sperling tbody'), /very good|good|enough|critical|beyond/);
    assert.match(await page.textContent('#run-info'), /Run time [\d.]+ s in this browser for 0\.3 s simulated/);
    // The time window and a channel picker redraw the chart.
    await page.fill('#window-t0', '0.1');
    await page.fill('#window-t1', '0.2');
    await page.press('#window-t1', 'Enter');
    await page.check('#pick-wheelset-z-wheelset3-accel_z');
    assert.ok(await inkFraction(page, '#chart-wheelset-z') > 0.01);
    await screenshot(page, 'laptop-results', true);
  });
});

test('the results fit a phone', async () => {
  await withPage(PHONE, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '0.2');
    await run(page);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `page is ${overflow}px wider than the phone`);
    await page.locator('[data-chart="body-z"]').scrollIntoViewIfNeeded();
    await screenshot(page, 'phone-results');
  });
});

test('cancel stops a long run and the worker restarts', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '20');
    await page.click('#run');
    await page.waitForFunction(() => document.querySelector('#progress').value >= 1, null, { timeout: 30_000 });
    assert.match(await page.textContent('#progress-text'), /% of simulated time, [\d.]+ s elapsed, about [\d.]+ s left/);
    await screenshot(page, 'laptop-running');
    await page.click('#cancel');
    assert.match(await page.textContent('#status'), /cancelled/);
    assert.equal(await page.isDisabled('#run'), false);
    await page.fill(input('simulation.duration_s'), '0.2');
    await run(page);
  });
});

test('an invalid field refuses the run with its message', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.fill(input('simulation.speed_km_per_h'), '-3');
    await page.click('#run');
    await page.waitForFunction(() => document.querySelector('#status').textContent.startsWith('Run refused'));
    // Told by the field's label, with a link that jumps to the field.
    assert.match(await page.textContent('#status'), /Run refused: 1 invalid value \(Speed/);
    await page.click('#status a.field-link');
    assert.equal(await page.evaluate(() => document.activeElement.closest('.field')?.dataset.path), 'simulation.speed_km_per_h');
    assert.match(await page.textContent(`${field('simulation.speed_km_per_h')} .error`), /must be between .* \(is -3 km\/h\)/);
    assert.equal(await page.getAttribute('body', 'data-runs'), null);
  });
});

test('a shared link round-trips to the same parameters and the same results', async () => {
  let url;
  let peaks;
  await withPage(LAPTOP, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '0.3');
    await page.fill(input('simulation.speed_km_per_h'), '60');
    await page.fill(input('flats.0.depth_m'), '2'); // mm
    await page.click('details.group:has(#f-irregularity-kind) > summary');
    await page.selectOption(input('irregularity.kind'), 'german-low');
    await page.fill(input('irregularity.seed'), '7');
    await run(page);
    await page.click('#copy-link');
    await page.waitForSelector('#copy-link[data-url]');
    url = await page.getAttribute('#copy-link', 'data-url');
    peaks = await page.$eval('table.channels tbody', (t) => t.innerText);
  });
  const hash = new URL(url).hash;
  assert.equal(hash, '#v1&irregularity.kind=german-low&irregularity.seed=7&simulation.speed_km_per_h=60&simulation.duration_s=0.3&flats.0.depth_m=0.002');
  await withPage(LAPTOP, url, async (page) => {
    await page.waitForSelector('body[data-runs="1"]', { timeout: 60_000 });
    assert.equal(await page.inputValue(input('simulation.speed_km_per_h')), '60');
    assert.equal(await page.inputValue(input('flats.0.depth_m')), '2');
    assert.equal(await page.inputValue(input('irregularity.kind')), 'german-low');
    assert.equal(await page.$eval('table.channels tbody', (t) => t.innerText), peaks, 'the same results');
  });
});

test('a bad link opens the defaults with a notice of what was ignored', async () => {
  await withPage(LAPTOP, '#v1&nonsense.x=3&simulation.speed_km_per_h=fast&vehicle.body_mass_kg=5&simulation.duration_s=0.2', async (page) => {
    const notice = await page.textContent('#problems');
    assert.match(notice, /nonsense\.x=3|nonsense\.x \(not a parameter\)/);
    assert.match(notice, /simulation\.speed_km_per_h=fast \(not a number\)/);
    assert.match(notice, /vehicle\.body_mass_kg=5 \(below 1000\)/);
    assert.equal(await page.inputValue(input('vehicle.body_mass_kg')), '38000');
    assert.equal(await page.inputValue(input('simulation.duration_s')), '0.2', 'what reads is applied');
    // A link that cannot be applied entirely runs nothing (neither its rest nor the defaults).
    assert.match(notice, /nothing was run/);
    await page.waitForTimeout(1500);
    assert.equal(await page.getAttribute('body', 'data-runs'), null);
    assert.equal(await page.getAttribute('body', 'data-running'), null);
    await screenshot(page, 'laptop-bad-link');
  });
  await withPage(LAPTOP, '#%E0%A4%A', async (page) => {
    assert.match(await page.textContent('#problems'), /not of a version this page reads|not readable/);
    assert.equal(await page.inputValue(input('vehicle.body_mass_kg')), '38000');
  });
});

test('a link with a measured profile keeps its other values and says the profile did not travel', async () => {
  // A measured profile never travels in a link: the page says so and runs nothing.
  await withPage(LAPTOP, '#v1&irregularity.kind=measured&simulation.speed_km_per_h=120&simulation.duration_s=0.2', async (page) => {
    assert.match(await page.textContent('#problems'), /Measured profile \(CSV\)/);
    assert.match(await page.textContent('#problems'), /nothing was run/);
    assert.equal(await page.inputValue(input('simulation.speed_km_per_h')), '120');
    assert.equal(await page.inputValue(input('simulation.duration_s')), '0.2');
    // The kind stays as the link gave it: the profile must be uploaded to run it.
    assert.equal(await page.inputValue(input('irregularity.kind')), 'measured');
    assert.equal(await page.getAttribute('body', 'data-runs'), null);
  });
});

test('a link whose track needs a smaller time step keeps its values and offers the step', async () => {
  await withPage(LAPTOP, '#v1&track.pad_damping_n_s_per_m=500000', async (page) => {
    assert.equal(await page.inputValue(input('track.pad_damping_n_s_per_m')), '500000', 'not reset');
    const error = `${field('simulation.time_step_s')} .error`;
    await page.waitForSelector(`${error} .suggest`);
    assert.equal(await page.textContent('#problems'), '', 'nothing of the link was ignored');
    assert.match(await page.textContent('#status'), /Run is refused/);
  });
});

test('a link pasted into the open page is applied', async () => {
  await withPage(LAPTOP, '', async (page, session) => {
    const loaded = page.waitForEvent('load');
    await page.evaluate(() => { location.hash = '#v1&simulation.speed_km_per_h=55&simulation.duration_s=0.1'; });
    await loaded;
    await page.waitForSelector('body[data-ready="true"]');
    assert.equal(await page.inputValue(input('simulation.speed_km_per_h')), '55');
    // The reload aborts what the old page still had in flight (its workers' blob URLs, the
    // module and its glue script that its spare run worker was loading: which of them depends
    // on how far the worker got).
    session.problems.splice(0, Infinity, ...session.problems.filter((p) => !/^request failed: (blob:.*|.*\/pkg\/railvib(_bg\.wasm|\.js)) net::ERR_ABORTED$/.test(p)));
  });
});

test('compare keeps A, runs B and shows B/A per channel', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '0.3');
    await run(page);
    await page.click('#keep-a');
    // Editing a parameter marks the results as stale.
    await page.fill(input('flats.0.depth_m'), '2');
    await page.waitForSelector('#result-card.stale');
    assert.match(await page.textContent('#stale-note'), /parameters have changed/);
    await run(page, 2);
    assert.equal(await page.$('#result-card.stale'), null, 'fresh after the run');
    // Labelled by what differs; A, B and B/A in the tables.
    assert.equal(await page.textContent('#compare-labels'), 'A: 1 mm · B: 2 mm');
    const head = await page.$$eval('table.channels thead th', (h) => h.map((x) => x.textContent));
    assert.deepEqual(head, ['Channel', 'Unit', 'Peak |x| A', 'Peak |x| B', 'Peak B/A', 'B at t (s)', 'rms A', 'rms B', 'rms B/A']);
    const row = await tableRow(page, 'contact.w1_left.force');
    const factor = Number(row[4]);
    assert.ok(Math.abs(Number(row[3]) / Number(row[2]) - factor) < 0.01, `B/A is B over A: ${row.join()}`);
    assert.ok(factor > 1.05, `a deeper flat strikes harder: ${row.join()}`);
    const irr = await tableRow(page, 'body.accel_z');
    assert.ok(Number.isFinite(Number(irr.at(-1))));
    assert.match(await page.textContent('table.sperling thead'), /Wz A.*Wz B.*B\/A/s);
    assert.match(await page.textContent('table.loads thead'), /Load A.*Load B.*B\/A/s);
    // The overlay opens on a window around the largest impact; the whole run is one click away.
    await page.locator('#chart-contact').scrollIntoViewIfNeeded();
    await page.waitForSelector('#chart-contact[data-window]');
    const w = await page.$eval('#chart-contact', (c) => c.dataset.window.split(',').map(Number));
    assert.ok(w[1] - w[0] < 0.2, `impact window ${w}`);
    await page.click('#window-whole');
    await page.waitForFunction(() => document.querySelector('#chart-contact').dataset.window === '0,0.3');
    await page.locator('[data-chart="contact"]').screenshot({ path: 'screenshots/laptop-compare-contact.png' });
    await screenshot(page, 'laptop-compare', true);
  });
});

test('downloads: channels CSV with the documented header, summary JSON, chart SVG', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '0.2');
    await run(page);
    const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#download-csv')]);
    // File names carry the scenario, so that a second export does not overwrite the first.
    assert.equal(csv.suggestedFilename(), 'railvib-80kmh-1mm-fe-even-channels.csv');
    const text = await readFile(await csv.path(), 'utf8');
    const lines = text.trimEnd().split('\n');
    const header = lines[0].split(',');
    assert.equal(header[0], 'time_s');
    for (const c of ['body.accel_z', 'body.accel_z_over_bogie1', 'bogie2.accel_pitch', 'wheelset4.accel_roll',
      'contact.w1_left.force', 'irregularity.w1_right.disp_z']) assert.ok(header.includes(c), c);
    assert.equal(lines[1].split(',').length, header.length);
    assert.equal(lines.length - 1, Number(await page.evaluate(() => document.querySelector('#run-info').textContent.match(/(\d+) samples/)[1])));
    const [json] = await Promise.all([page.waitForEvent('download'), page.click('#download-json')]);
    const doc = JSON.parse(await readFile(await json.path(), 'utf8'));
    assert.equal(doc.params.simulation.duration_s, 0.2);
    assert.equal(doc.static.wheel_loads_n.length, 8);
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('[data-chart="body-z"] button.svg')]);
    assert.match(await readFile(await svg.path(), 'utf8'), /^<svg[\s\S]*<\/svg>\s*$/);
    const [png] = await Promise.all([page.waitForEvent('download'), page.click('[data-chart="body-z"] button.png')]);
    assert.match(png.suggestedFilename(), /^railvib-body-z-80kmh-1mm-fe-even\.png$/);
    // The PNG is the SVG (with its legend and the scenario in its title) rasterised, not the
    // canvas as drawn: that fallback would show a problem.
    const pngBytes = await readFile(await png.path());
    assert.equal(pngBytes.subarray(1, 4).toString(), 'PNG');
    assert.equal(await page.$eval('#problems', (p) => p.textContent), '');
    const svgText = await readFile(await svg.path(), 'utf8');
    assert.match(svgText, /Car body vertical acceleration — 80 km\/h, 1 mm flat, fe rail, even track/);
    assert.match(svgText, /body accel z_over_bogie1/, 'the legend names the curves');
    const [units] = await Promise.all([page.waitForEvent('download'), page.click('#download-units')]);
    const unitLines = (await readFile(await units.path(), 'utf8')).trimEnd().split('\n');
    assert.ok(unitLines.some((l) => /^contact\.w1_left\.force,N$/.test(l)), unitLines.slice(0, 4).join('|'));
  });
});

test('the presets load Table 1 on an even and on a rough track', async () => {
  await withPage(LAPTOP, '', async (page) => {
    // The core's presets (params::PRESETS), the paper's model among them.
    const names = await page.$$eval('#preset option', (o) => o.map((x) => x.value).filter(Boolean));
    assert.deepEqual(names, ['table1', 'table1-rough', 'paper', 'paper-rough', 'paper-local']);
    await page.selectOption('#preset', 'table1-rough');
    assert.equal(await page.inputValue(input('irregularity.kind')), 'german-low');
    await page.selectOption('#preset', 'table1');
    assert.equal(await page.inputValue(input('irregularity.kind')), 'none');
    assert.equal(await page.inputValue(input('vehicle.body_mass_kg')), '38000');
    await page.selectOption('#preset', 'paper');
    assert.equal(await page.inputValue(input('track.rail_model')), 'paper-zone');
    assert.equal(await page.inputValue(input('flats.0.shape')), 'equivalent-dip');
    assert.match(await page.textContent('#status'), /^Preset: /);
  });
});

test('a run longer than 5 s shows the EN 12299 comfort values with their classes', async () => {
  await withPage(LAPTOP, '', async (page) => {
    await page.fill(input('simulation.duration_s'), '6');
    await page.click('details.group:has(#f-track-rail_model) > summary');
    await page.selectOption(input('track.rail_model'), 'local');
    await run(page);
    const rows = await page.$$eval('table.comfort tbody tr', (r) => r.map((x) => x.innerText.split('\t')));
    assert.deepEqual(rows.map((r) => r[0]), ['body.accel_z', 'body.accel_z_over_bogie1', 'body.accel_z_over_bogie2']);
    for (const r of rows) {
      const [wb, cc, nmv] = r.slice(1, 4).map(Number);
      assert.ok(wb > 0 && cc > 0 && nmv > 0, r.join());
      assert.match(r[4], /^(very comfortable|comfortable|medium|uncomfortable|very uncomfortable) at best$/);
      assert.match(r[5], /^1 \(standard: 60\)$/);
    }
    await page.locator('table.comfort').screenshot({ path: 'screenshots/laptop-comfort-table.png' });
    // The JSON summary carries the same numbers.
    const [json] = await Promise.all([page.waitForEvent('download'), page.click('#download-json')]);
    const doc = JSON.parse(await readFile(await json.path(), 'utf8'));
    assert.equal(Number(doc.comfort['body.accel_z'].n_mv_vertical_part.toPrecision(3)), Number(rows[0][3]));
  });
});

test('a time step beyond the stability limit is marked at its field with the step to use', async () => {
  await withPage(LAPTOP, '', async (page) => {
    // Valid on its own (the field allows up to 1 ms) but beyond the explicit method's
    // stability limit for the `fe` mesh (about 2.7e-5 s): the core's preflight says so at the
    // field, with the limit and the step to use, and Run is refused until it is changed.
    await page.fill(input('simulation.duration_s'), '0.1');
    await page.fill(input('simulation.time_step_s'), '0.0001');
    const error = `${field('simulation.time_step_s')} .error`;
    await page.waitForFunction((sel) => /stability limit/.test(document.querySelector(sel)?.textContent ?? ''), error);
    const text = await page.textContent(error);
    assert.match(text, /exceeds the stability limit \d\.\d{4}e-5 s .* use at most (\d\.\d{3}e-5) s/);
    const advised = text.match(/use at most (\d\.\d{3}e-5) s/)[1];
    await page.click('#run');
    await page.waitForFunction(() => /^Run refused/.test(document.querySelector('#status').textContent));
    assert.match(await page.textContent('#status'), /\(Time step\)/);
    // The field offers the advised step as a button; it sets the field, and that step runs.
    assert.equal(Number((await page.textContent(`${error} .suggest`)).replace(/^Use /, '')), Number(advised));
    await page.click(`${error} .suggest`);
    assert.equal(Number(await page.inputValue(input('simulation.time_step_s'))), Number(advised));
    await page.waitForSelector(error, { state: 'hidden' });
    await page.fill(input('simulation.output_rate_hz'), '1000');
    await run(page);
    assert.equal((await page.$$('#problems [data-kind="run"]')).length, 0);
  });
});

test('the form and the run work from the keyboard alone', async () => {
  await withPage(LAPTOP, '', async (page) => {
    // Every control has a label a screen reader announces.
    const unlabelled = await page.$$eval('form :is(input, select, button), .controls :is(button, select)', (els) => els
      .filter((e) => !(e.labels?.length || e.getAttribute('aria-label') || e.textContent.trim()))
      .map((e) => e.outerHTML.slice(0, 80)));
    assert.deepEqual(unlabelled, []);
    // The first Tab reaches the skip link; it leads to the run controls, Run one Tab on.
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'skip-link');
    await page.keyboard.press('Enter');
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'run');
    // Distinct names: the view button is not called Run as the button is.
    const names = await page.$$eval('button', (b) => b.map((x) => x.textContent.trim()));
    assert.equal(names.filter((n) => n === 'Run simulation').length, 1);
    assert.ok(!names.includes('Run'));
    // Open the simulation group with Enter on its summary, type a duration, run with Ctrl+Enter.
    await page.focus('details.group:has(#f-simulation-duration_s) > summary');
    const open = await page.$eval('details.group:has(#f-simulation-duration_s)', (d) => d.open);
    if (!open) await page.keyboard.press('Enter');
    assert.equal(await page.$eval('details.group:has(#f-simulation-duration_s)', (d) => d.open), true);
    await page.focus(input('simulation.duration_s'));
    await page.keyboard.press('Control+A');
    await page.keyboard.type('0.2');
    await page.keyboard.press('Control+Enter');
    await page.waitForSelector('body[data-runs="1"]', { timeout: 60_000 });
    assert.match(await page.textContent('#status'), /^Run complete: 0\.2 s simulated/);
    // The focus stays on the control that started the run.
    assert.equal(await page.evaluate(() => document.activeElement.closest('.field')?.dataset.path), 'simulation.duration_s');
    // The focus ring is visible on a focused control.
    const outline = await page.$eval(input('simulation.duration_s'), (e) => { e.focus(); return getComputedStyle(e).outlineStyle; });
    assert.notEqual(outline, 'none');
  });
});

test('a link carries as many flats as the core allows, and no more', async () => {
  // The limit is the core's (MAX_FLATS, 32), not a number of the page's own.
  await withPage(LAPTOP, '#v1&flats.n=20&simulation.duration_s=0.2', async (page) => {
    assert.equal(await page.$$eval('fieldset.item', (f) => f.length), 20);
    assert.doesNotMatch(await page.textContent('#problems'), /flats\.n/);
    await page.waitForSelector('body[data-runs="1"]', { timeout: 60_000 });
  });
  await withPage(LAPTOP, '#v1&flats.n=33', async (page) => {
    assert.match(await page.textContent('#problems'), /flats\.n=33 \(must be a whole number from 0 to 32\)/);
    assert.equal(await page.$$eval('fieldset.item', (f) => f.length), 1);
  });
});
