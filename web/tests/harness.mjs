// Shared helpers of the browser tests: start the real safefall server on a free port, drive
// Debian's Chromium through playwright-core, collect console errors, keep screenshots.
//
// Env: SAFEFALL_BIN (default <repo>/build/safefall), SAFEFALL_SCREENSHOTS (default
// <repo>/artifacts/screenshots), CHROMIUM (default /usr/bin/chromium).

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, afterEach, after } from 'node:test';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
export const repoRoot = path.resolve(here, '..', '..');
export const webRoot = path.join(repoRoot, 'web');
export const serverBin = path.resolve(repoRoot, process.env.SAFEFALL_BIN ?? 'build/safefall');
export const screenshotDir = path.resolve(repoRoot, process.env.SAFEFALL_SCREENSHOTS ?? 'artifacts/screenshots');
const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';

// Flags that work here: software WebGL 2 (ANGLE on SwiftShader), no network side traffic.
export const kChromiumArgs = [
  '--headless', '--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--disable-dev-shm-usage',
];

export function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.unref();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Starts `safefall serve` and waits until GET /api/v1/health answers.
export async function startServer({ port, extraArgs = [], timeout_ms = 60000 } = {}) {
  if (!fs.existsSync(serverBin)) {
    throw new Error(`server binary not found: ${serverBin} (build it, or set SAFEFALL_BIN)`);
  }
  const p = port ?? (await freePort());
  // Trials in memory unless the test names its own (temporary) --data: never the user's data dir.
  const data = extraArgs.includes('--data') ? [] : ['--data', ':memory:'];
  const args = ['serve', '--host', '127.0.0.1', '--port', String(p), '--web-root', webRoot, ...data, ...extraArgs];
  const proc = spawn(serverBin, args, { cwd: repoRoot, stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  proc.stdout.on('data', (d) => { log += d; });
  proc.stderr.on('data', (d) => { log += d; });
  let exited = null;
  proc.on('exit', (code, signal) => { exited = { code, signal }; });
  const url = `http://127.0.0.1:${p}`;
  const t0 = Date.now();
  for (;;) {
    if (exited) throw new Error(`safefall serve exited early (${JSON.stringify(exited)}):\n${log}`);
    try {
      const r = await fetch(`${url}/api/v1/health`);
      if (r.ok) break;
    } catch {
      // not listening yet
    }
    if (Date.now() - t0 > timeout_ms) {
      proc.kill('SIGKILL');
      throw new Error(`safefall serve did not answer /api/v1/health within ${timeout_ms} ms:\n${log}`);
    }
    await sleep(100);
  }
  return {
    port: p,
    url,
    proc,
    log: () => log,
    async stop() {
      if (exited) return;
      const done = new Promise((r) => proc.once('exit', r));
      proc.kill('SIGTERM');
      const killer = setTimeout(() => proc.kill('SIGKILL'), 5000);
      await done;
      clearTimeout(killer);
    },
  };
}

export async function api(server, method, route, body) {
  const r = await fetch(`${server.url}${route}`, {
    method,
    headers: body === undefined ? {} : { 'Content-Type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const text = await r.text();
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  if (!r.ok) throw new Error(`${method} ${route} → HTTP ${r.status}: ${text}`);
  return json;
}

export function launchBrowser() {
  return chromium.launch({ executablePath: chromiumPath, args: kChromiumArgs });
}

// One browser test file's set-up, registered with node:test: before() starts the server and
// Chromium, after() closes both; every page (browser context) still open when a test ends is
// closed after it, whether it passed or failed, so a failing test leaves no page rendering (and
// no page of its own) in the tests after it.
// server: startServer()'s options, a function returning them (awaited in before(), e.g. to
// start a bridge first), or null for a test that starts suite.server itself. prepare(suite): runs
// after both have started, in the same before() (a second top-level before() would not wait for
// this one). finish(): runs last in after(), once the server has stopped (e.g. stop the bridge).
// Returns {server, browser, open(viewerOptions)}: open() is openViewer() on the suite's server.
export function viewerSuite({ server = {}, prepare = null, finish = null } = {}) {
  const suite = {
    server: null,
    browser: null,
    open: (options) => openViewer(suite.browser, suite.server, options),
  };
  const closePages = async () => {
    for (const context of suite.browser?.contexts() ?? []) await context.close().catch(() => {});
  };
  before(async () => {
    if (server !== null) suite.server = await startServer(typeof server === 'function' ? await server() : server);
    suite.browser = await launchBrowser();
    if (prepare) await prepare(suite);
  });
  afterEach(closePages);
  after(async () => {
    await closePages();
    await suite.browser?.close();
    await suite.server?.stop();
    if (finish) await finish();
  });
  return suite;
}

// Opens the viewer and waits until the scene is built from /model and the stream is on.
// Returns {page, consoleErrors} (consoleErrors: console 'error' messages and page errors).
// beforeGoto(page): runs before the page loads (e.g. page.route to hold a response).
export async function openViewer(browser, server, { width = 1280, height = 800, acceptDownloads = false, beforeGoto = null } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, acceptDownloads });
  // Software WebGL on a shared 2-core machine can take seconds per frame under load: generous
  // waits for the page's controls (a real failure still fails, only later).
  context.setDefaultTimeout(90000);
  const page = await context.newPage();
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`pageerror: ${e.message}`));
  if (beforeGoto) await beforeGoto(page);
  await page.goto(`${server.url}/`);
  await page.waitForFunction(() => window.safefall && window.safefall.modelLoads >= 1 && window.safefall.connected &&
    window.safefall.latest !== null, null, { timeout: 60000 });
  return { page, context, consoleErrors };
}

export async function screenshot(page, name) {
  fs.mkdirSync(screenshotDir, { recursive: true });
  const file = path.join(screenshotDir, `${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

// Fraction of canvas pixels that differ from the background colour, and the number of distinct
// (quantised) colours: a blank or failed WebGL canvas gives ~0 and 1.
export function canvasStats(page) {
  return page.evaluate(() => {
    const src = document.getElementById('scene');
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const bg = [0xe8, 0xed, 0xf2];
    let differ = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4 * 7) {
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 24) differ++;
      colours.add(((d[i] >> 4) << 8) | ((d[i + 1] >> 4) << 4) | (d[i + 2] >> 4));
    }
    return { width: c.width, height: c.height, differFraction: differ / (d.length / (4 * 7)), colours: colours.size };
  });
}

// Polls fn() until it returns a truthy value; returns it.
export async function until(fn, { timeout_ms = 20000, period_ms = 100, what = 'condition' } = {}) {
  const t0 = Date.now();
  let last;
  for (;;) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    if (Date.now() - t0 > timeout_ms) throw new Error(`timed out after ${timeout_ms} ms waiting for ${what} (last: ${last})`);
    await sleep(period_ms);
  }
}
