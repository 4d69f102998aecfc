// The offline copy: once loaded, the page opens and runs with the network gone (www/sw.js),
// and the service worker's file list covers every file the page is built from.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readdir, readFile, writeFile } from 'node:fs/promises';
import { join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, open, BASE_URL, LAPTOP } from './browser.mjs';

const WWW = fileURLToPath(new URL('../../www/', import.meta.url));

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser?.close(); });

async function files(dir) {
  const out = [];
  for (const e of await readdir(dir, { withFileTypes: true })) {
    const path = join(dir, e.name);
    if (e.isDirectory()) out.push(...await files(path));
    else out.push(relative(WWW, path));
  }
  return out;
}

test('the service worker caches every file of the page', async () => {
  const sw = await readFile(join(WWW, 'sw.js'), 'utf8');
  const listed = new Set([...sw.matchAll(/^\s+'([^']+)',$/gm)].map((m) => m[1]));
  // Type declarations, the worker itself and its build stamp are not loaded by the page; the
  // documentation and the source shipped beside it are links, not needed to run offline.
  const needed = (await files(WWW)).filter((f) => !/\.d\.ts$|^sw\.js$|^pkg\/build\.js$|\.gitignore$|^pkg\/docs\/|^pkg\/railvib-source\.tar\.gz$/.test(f));
  assert.deepEqual(needed.filter((f) => !listed.has(f)), [], 'files missing from sw.js FILES');
});

test('once loaded, the page opens and runs offline', async () => {
  const session = await open(browser, LAPTOP, '');
  const { page } = session;
  try {
    await page.evaluate(() => navigator.serviceWorker.ready);
    await page.context().setOffline(true);
    await page.goto(`${BASE_URL}?offline#v1&simulation.duration_s=0.1`);
    await page.waitForSelector('body[data-runs="1"]', { timeout: 60_000 });
    assert.match(await page.textContent('#status'), /^Run complete: 0\.1 s simulated/);
    await page.context().setOffline(false);
    // Failed requests while offline are the point of the test; nothing else may go wrong.
    assert.deepEqual(session.problems.filter((p) => !p.startsWith('request failed')), []);
  } finally {
    await session.close();
  }
});

test('a new build replaces the offline copy as a whole', async () => {
  const stampFile = join(WWW, 'pkg', 'build.js');
  const original = await readFile(stampFile, 'utf8');
  const build = original.match(/RAILVIB_BUILD = '([0-9a-f]+)'/)[1];
  const session = await open(browser, LAPTOP, '');
  const { page } = session;
  try {
    await page.evaluate(() => navigator.serviceWorker.ready);
    const keys = () => page.evaluate(() => caches.keys());
    assert.deepEqual(await keys(), [`railvib-${build}`], 'one copy, named after the build');
    // Another build: the stamp changes, the browser installs the worker anew.
    await writeFile(stampFile, original.replace(build, 'feedfacecafebeef'));
    await page.evaluate(() => navigator.serviceWorker.getRegistration().then((r) => r.update()));
    // The new copy is complete before the old one goes (install, then activate).
    let now = await keys();
    for (let i = 0; i < 300 && !(now.length === 1 && now[0] === 'railvib-feedfacecafebeef'); i++) {
      await page.waitForTimeout(100);
      now = await keys();
    }
    assert.deepEqual(now, ['railvib-feedfacecafebeef'], 'the old copy replaced by the new one');
    const cached = await page.evaluate(async () => (await (await caches.open('railvib-feedfacecafebeef')).keys()).length);
    assert.ok(cached >= 10, `every file in the new copy (${cached})`);
    assert.deepEqual(session.problems, []);
  } finally {
    await writeFile(stampFile, original);
    await session.close();
  }
});
