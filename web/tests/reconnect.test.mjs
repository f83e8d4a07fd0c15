// After a server restart the page shows a banner, reconnects by itself, reloads the scene and
// streams again.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launchBrowser, openViewer, screenshot, until, freePort } from './harness.mjs';

let server, browser;
after(async () => {
  await browser?.close();
  await server?.stop();
});

// Chromium itself logs each refused WebSocket/HTTP connection while the server is down.
const expectedWhileDown = /WebSocket connection to .* failed|ERR_CONNECTION_REFUSED|Failed to load resource/;

test('page reconnects after a server restart', { timeout: 180000 }, async () => {
  const port = await freePort();
  server = await startServer({ port });
  browser = await launchBrowser();
  const { page, context, consoleErrors } = await openViewer(browser, server);
  const session0 = await page.evaluate(() => window.safefall.sessionId);
  const loads0 = await page.evaluate(() => window.safefall.modelLoads);

  await server.stop();
  await until(() => page.isVisible('#banner'), { what: 'disconnect banner' });
  assert.match(await page.textContent('#banner'), /reconnecting/);
  assert.equal(await page.textContent('#conn-pill'), 'disconnected');
  await screenshot(page, 'reconnect_banner');

  server = await startServer({ port });
  await until(() => page.evaluate(() => window.safefall.connected), { timeout_ms: 30000, what: 'reconnected' });
  await until(async () => !(await page.isVisible('#banner')), { what: 'banner hidden' });
  const session1 = await page.evaluate(() => window.safefall.sessionId);
  if (session0 !== null && session1 !== session0) {
    // A new server instance: the page rebuilt the scene from its /model.
    await until(() => page.evaluate((n) => window.safefall.modelLoads > n, loads0), { what: 'scene reloaded' });
  }
  // The stream flows again.
  const t0 = await until(() => page.evaluate(() => window.safefall.latest?.time_s), { what: 'state' });
  await until(() => page.evaluate((t) => window.safefall.latest.time_s > t, t0), { what: 'sim time advancing' });
  assert.equal(await page.textContent('#conn-pill'), 'connected');
  const unexpected = consoleErrors.filter((e) => !expectedWhileDown.test(e));
  assert.deepEqual(unexpected, []);
  await context.close();
});
