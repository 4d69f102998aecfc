// End-to-end: a measured irregularity profile uploaded as CSV: a bad file is refused at the
// field with the core reader's message; a profile too short for the run is refused at the field
// with the core's reason before the run; the shared link names the profile as not travelling.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, open, LAPTOP } from './browser.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

const csv = (name, text) => ({ name, mimeType: 'text/csv', buffer: Buffer.from(text) });

test('a measured profile: bad CSV refused at the field, one too short for the run refused with the core reason', async () => {
  const session = await open(browser, LAPTOP);
  const { page } = session;
  try {
    await page.click('details.group:has(#f-irregularity-kind) > summary');
    await page.setInputFiles('#f-irregularity-measured', csv('bad.csv', 'x_m,left_m,right_m\n0,0,0\nzero,1,1\n'));
    await page.waitForSelector('#f-irregularity-measured-err:not([hidden])');
    assert.match(await page.textContent('#f-irregularity-measured-err'), /line 3: x_m = `zero` is not a number/);
    // Choosing the measured kind keeps the file's own reason (not "no profile is loaded").
    await page.selectOption('#f-irregularity-kind', 'measured');
    await page.waitForFunction(() => document.querySelector('#status').textContent.includes('invalid value'));
    assert.match(await page.textContent('#f-irregularity-measured-err'), /bad\.csv.*line 3: x_m = `zero` is not a number/s);
    await page.selectOption('#f-irregularity-kind', 'none');

    // 0 … 1 m of rail: far shorter than 0.2 s at 80 km/h (4.4 m) needs.
    await page.setInputFiles('#f-irregularity-measured', csv('short.csv', 'x_m,left_m,right_m\n0,0,0\n0.5,0.0001,0\n1,0,0.0001\n'));
    await page.waitForFunction(() => document.querySelector('#f-irregularity-measured-help').textContent.startsWith('Loaded short.csv: 3 points'));
    await page.selectOption('#f-irregularity-kind', 'measured');
    await page.fill('#f-simulation-duration_s', '0.2');
    await page.click('#run');
    await page.waitForFunction(() => /^Run refused/.test(document.querySelector('#status').textContent));
    assert.match(await page.textContent('#status'), /Run refused: 1 invalid value \(Measured profile \(CSV\)\)/);
    const error = await page.textContent('#f-irregularity-measured-err');
    assert.match(error, /^measured profile covers x = 0 … 1 m but must cover 0 … 4\.44\d* m/);
    assert.match(await page.textContent('#share-note'), /measured irregularity profile .* does not travel in the link/);
    assert.deepEqual(session.problems, []);
  } finally {
    await session.close();
  }
});
