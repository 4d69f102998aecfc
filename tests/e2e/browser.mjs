// Shared set-up of the end-to-end tests: Debian's Chromium driven by playwright-core (which
// never downloads a browser), with the flags that keep it off the closed network, and a page
// wrapper that records every console error, page error and failed request.
import { chromium } from 'playwright-core';
import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const BASE_URL = process.env.BASE_URL ?? 'http://127.0.0.1:8080/';
export const SCREENSHOTS = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'screenshots');

const FLAGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];

export function launch(options = {}) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: FLAGS,
    headless: true,
    ...options,
  });
}

export const LAPTOP = { viewport: { width: 1366, height: 900 }, deviceScaleFactor: 1 };
export const PHONE = {
  viewport: { width: 390, height: 844 },
  deviceScaleFactor: 3,
  isMobile: true,
  hasTouch: true,
};

/**
 * Opens the site in a fresh context; returns { page, problems, close }. `problems` collects
 * console errors, uncaught page errors, failed requests and HTTP errors, as text.
 */
export async function open(browser, contextOptions = LAPTOP, path = '') {
  const context = await browser.newContext(contextOptions);
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on('response', (r) => {
    if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  await page.goto(new URL(path, BASE_URL).href);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30_000 });
  return { page, problems, close: () => context.close() };
}

/** Saves screenshots/<name>.png (the viewport, or the whole page with fullPage). */
export async function screenshot(page, name, fullPage = false) {
  mkdirSync(SCREENSHOTS, { recursive: true });
  await page.screenshot({ path: join(SCREENSHOTS, `${name}.png`), fullPage });
}

/** Fraction of the canvas' pixels that are not white (0 for a blank chart). */
export function inkFraction(page, selector) {
  return page.$eval(selector, (canvas) => {
    const { width, height } = canvas;
    const data = canvas.getContext('2d').getImageData(0, 0, width, height).data;
    let ink = 0;
    for (let i = 0; i < data.length; i += 4) {
      if (data[i] < 240 || data[i + 1] < 240 || data[i + 2] < 240) ink++;
    }
    return ink / (width * height);
  });
}

/**
 * Compares two parsed documents (JSON values, or CSV tables as arrays of rows) field by
 * field: the same structure, keys, strings and booleans, and every pair of numbers within
 * `tolerance` relative (|x − y| ≤ tolerance · max(|x|, |y|, floor(where))). `floor(where)`
 * gives a magnitude below which differences are absolute (default 0: purely relative).
 * Returns { mismatches: [text], worst: {rel, where, a, b} }.
 */
export function compareDocuments(a, b, tolerance, floor = () => 0) {
  const mismatches = [];
  let worst = { rel: 0, where: 'nowhere' };
  const walk = (x, y, where) => {
    if (typeof x === 'number' && typeof y === 'number') {
      const scale = Math.max(Math.abs(x), Math.abs(y), floor(where));
      const rel = x === y ? 0 : Math.abs(x - y) / scale;
      if (rel > worst.rel) worst = { rel, where, a: x, b: y };
      if (!(rel <= tolerance)) mismatches.push(`${where}: ${x} against ${y}`);
    } else if (x && y && typeof x === 'object' && typeof y === 'object') {
      if (Array.isArray(x) !== Array.isArray(y)) mismatches.push(`${where}: a list against an object`);
      const keys = new Set([...Object.keys(x), ...Object.keys(y)]);
      for (const k of keys) walk(x[k], y[k], `${where}.${k}`);
    } else if (x !== y) {
      mismatches.push(`${where}: ${JSON.stringify(x)} against ${JSON.stringify(y)}`);
    }
  };
  walk(a, b, '');
  return { mismatches, worst };
}

/** A CSV text as rows of cells, numbers where a cell reads as one. */
export const csvCells = (text) => text.trim().split('\n').map((line) => line.split(',')
  .map((c) => (c !== '' && Number.isFinite(Number(c)) ? Number(c) : c)));
