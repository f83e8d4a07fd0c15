// What a live demo ran into (docs/viewer.md): a headless trial missing from the trials table
// (an older, slower list refresh wrote over the newer one); the CoM-track plot cutting tracks
// and objects off (its equal-scale range was computed for the container, not the plot area)
// and clipping its horizontal axis label; auto's candidates not saying which were shaped, their
// 3D labels on top of each other; a trial where auto chose shaping itself not saying so; the
// push Preset's label alone on its line.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launchBrowser, openViewer, screenshot, api, until } from './harness.mjs';

let server, browser;
before(async () => {
  server = await startServer();
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

test('a headless trial stays in the table when an older list refresh answers late', { timeout: 240000 }, async () => {
  // The page's first GET /api/v1/trials is answered with the list as it was then, but only after
  // the headless trial's own refresh: the late, older list must not replace the newer one.
  let release = null;
  let held = false;
  const released = new Promise((resolve) => { release = resolve; });
  const { page, context, consoleErrors } = await openViewer(browser, server, {
    beforeGoto: (p) => p.route((u) => new URL(u).pathname === '/api/v1/trials', async (route) => {
      if (held || route.request().method() !== 'GET') return route.continue();
      held = true;
      const response = await route.fetch();  // the list before the trial
      await released;
      await route.fulfill({ response });
    }),
  });
  await page.selectOption('#support-action', 'none');
  await page.setChecked('#inertia-shaping', false);
  await page.click('#trial-btn');
  const note = await until(() => page.evaluate(() => window.safefall.notes.find((n) => n.startsWith('Headless trial #')) ?? null),
    { timeout_ms: 120000, what: 'the headless trial toast' });
  const id = Number(note.match(/#(\d+)/)[1]);
  await until(() => page.evaluate((i) => window.safefall.trialIds().includes(i), id), { what: `trial ${id} listed` });
  assert.ok(held, 'the first list request was held');
  release();
  await page.waitForTimeout(2500);  // the late answer arrives and is handled
  assert.ok(await page.evaluate((i) => window.safefall.trialIds().includes(i), id),
    `trial ${id} dropped from the table by the late list (${await page.evaluate(() => window.safefall.trialIds())})`);
  assert.ok(await page.isVisible(`#trials-table tr[data-id="${id}"]`));
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
