// A dropped connection to the same server reconnects without rebuilding anything (the trial list
// stays); after a server restart the page shows a banner, reconnects by itself, rebuilds the scene
// (freeing the old one's GPU buffers) and streams again.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, startServer, screenshot, until, freePort, api } from './harness.mjs';

// No server at the start: the test starts it on a port it keeps across the restart.
const suite = viewerSuite({ server: null });

// Chromium itself logs each refused WebSocket/HTTP connection while the server is down.
const expectedWhileDown = /WebSocket connection to .* failed|ERR_CONNECTION_REFUSED|Failed to load resource/;

test('page reconnects after a server restart', { timeout: 180000 }, async () => {
  const port = await freePort();
  suite.server = await startServer({ port });
  const { page, context, consoleErrors } = await suite.open();
  const trial = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 2,
    push: { heading_deg: 0, force_N: 40, duration_s: 0.2 } });
  await page.click('#trials-refresh');
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id), { what: 'trial listed' });
  const loads0 = await page.evaluate(() => window.safefall.modelLoads);
  const server0 = await page.evaluate(() => window.safefall.serverId);
  const conn0 = await page.evaluate(() => window.safefall.sessionId);
  const gpu0 = await page.evaluate(() => window.safefall.gpuMemory());

  // A network drop: a new connection (new session_id), the same server: nothing is rebuilt.
  await page.evaluate(() => window.safefall.dropConnection());
  await until(() => page.evaluate((c) => window.safefall.connected && window.safefall.sessionId !== c, conn0), { what: 'reconnected' });
  await page.waitForTimeout(500);
  assert.equal(await page.evaluate(() => window.safefall.serverId), server0);
  assert.equal(await page.evaluate(() => window.safefall.modelLoads), loads0, 'a reconnect rebuilt the scene');
  assert.ok(await page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id), 'a reconnect forgot the trial list');

  await suite.server.stop();
  await until(() => page.isVisible('#banner'), { what: 'disconnect banner' });
  assert.match(await page.textContent('#banner'), /reconnecting/);
  assert.equal(await page.textContent('#conn-pill'), 'disconnected');
  await screenshot(page, 'reconnect_banner');

  suite.server = await startServer({ port });
  await until(() => page.evaluate(() => window.safefall.connected), { timeout_ms: 30000, what: 'reconnected' });
  await until(async () => !(await page.isVisible('#banner')), { what: 'banner hidden' });
  // A new server process (new server_id): the page rebuilt the scene from its /model and freed
  // the old build: as many geometries and materials alive as before.
  assert.notEqual(await page.evaluate(() => window.safefall.serverId), server0);
  await until(() => page.evaluate((n) => window.safefall.modelLoads > n, loads0), { what: 'scene reloaded' });
  await page.waitForTimeout(300);
  const gpu1 = await page.evaluate(() => window.safefall.gpuMemory());
  assert.ok(gpu1.geometries <= gpu0.geometries + 2, `geometries ${gpu0.geometries} → ${gpu1.geometries} after one rebuild (not disposed)`);
  assert.ok(gpu1.textures <= gpu0.textures + 2, `textures ${gpu0.textures} → ${gpu1.textures}`);
  // The stream flows again.
  const t0 = await until(() => page.evaluate(() => window.safefall.latest?.time_s), { what: 'state' });
  await until(() => page.evaluate((t) => window.safefall.latest.time_s > t, t0), { what: 'sim time advancing' });
  assert.equal(await page.textContent('#conn-pill'), 'connected');
  const unexpected = consoleErrors.filter((e) => !expectedWhileDown.test(e));
  assert.deepEqual(unexpected, []);
  await context.close();
});
