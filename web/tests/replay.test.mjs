// A trial picked from the list replays in 3D: the scrubber moves the CoM track marker (and the
// robot when the trial carries body frames); JSON and CSV downloads hold the trial.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { startServer, launchBrowser, openViewer, screenshot, api, until } from './harness.mjs';

let server, browser, trial;
before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  // A headless trial through the API (does not disturb the live simulation).
  trial = await api(server, 'POST', '/api/v1/trials', {
    pose: 'stand',
    push: { heading_deg: 90, force_N: 40, duration_s: 2.0, release_on_trigger: true },
    controller: { support_action: 'none', inertia_shaping: false, target_heading_deg: null, enabled: true },
    max_time_s: 5,
  });
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

test('replay scrubber moves the track marker (and the robot), downloads work', { timeout: 180000 }, async () => {
  assert.ok(Array.isArray(trial.com_track) && trial.com_track.length > 2, 'trial has a com_track');
  const { page, context, consoleErrors } = await openViewer(browser, server, { acceptDownloads: true });
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id),
    { what: `trial ${trial.id} in the page's list` });
  await page.click(`#trials-table tr[data-id="${trial.id}"]`);
  const r = await until(() => page.evaluate(() => window.safefall.replay), { what: 'replay started' });
  assert.equal(r.id, trial.id);
  assert.equal(await page.isVisible('#replay-badge'), true);
  if (r.playing) await page.click('#replay-play');
  await until(() => page.evaluate(() => window.safefall.replay && !window.safefall.replay.playing), { what: 'replay paused' });

  await page.fill('#replay-scrub', '0');
  await page.waitForTimeout(200);
  const a = await page.evaluate(() => ({ m: window.safefall.replayMarker(), torso: window.safefall.bodyPosition('torso'), t: window.safefall.replay.t }));
  const label0 = await page.textContent('#replay-time');
  await screenshot(page, 'replay_start');
  await page.fill('#replay-scrub', '1000');
  await page.waitForTimeout(200);
  const b = await page.evaluate(() => ({ m: window.safefall.replayMarker(), torso: window.safefall.bodyPosition('torso'), t: window.safefall.replay.t }));
  await screenshot(page, 'replay_end');
  const first = trial.com_track[0], last = trial.com_track[trial.com_track.length - 1];
  // The marker sits on the trial's CoM at the scrubbed times.
  assert.ok(dist(a.m, first.slice(1)) < 0.01, `marker at start ${a.m} vs com_track ${first}`);
  assert.ok(dist(b.m, last.slice(1)) < 0.01, `marker at end ${b.m} vs com_track ${last}`);
  assert.ok(dist(a.m, b.m) > 0.05, `marker moved only ${dist(a.m, b.m)} m`);
  assert.ok(b.t > a.t);
  assert.notEqual(await page.textContent('#replay-time'), label0);
  if (r.hasFrames) assert.ok(dist(a.torso, b.torso) > 0.05, `robot moved only ${dist(a.torso, b.torso)} m`);

  // Play runs to the end by itself.
  await page.fill('#replay-scrub', '0');
  await page.click('#replay-play');
  await until(() => page.evaluate(() => window.safefall.replay.t > window.safefall.replay.t0), { what: 'playing advances' });

  const [json] = await Promise.all([page.waitForEvent('download'), page.click('#replay-json')]);
  const parsed = JSON.parse(fs.readFileSync(await json.path(), 'utf8'));
  assert.equal(parsed.id, trial.id);
  assert.equal(parsed.com_track.length, trial.com_track.length);
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#replay-csv')]);
  const lines = fs.readFileSync(await csv.path(), 'utf8').trim().split('\n');
  assert.match(lines[1], /^t_s,com_x_m,com_y_m,com_z_m/);
  assert.equal(lines.length, 2 + trial.com_track.length);

  // "Run headless trial" runs the panel's push on the server; the result joins the list.
  const before = await page.evaluate(() => window.safefall.trialIds());
  await page.fill('#push-heading', '-90');
  await page.fill('#push-force', '40');
  await page.fill('#push-duration', '2');
  await page.setChecked('#push-release', true);
  await page.click('#trial-btn');
  const added = await until(() => page.evaluate((b) => window.safefall.trialIds().find((id) => !b.includes(id)), before),
    { timeout_ms: 90000, what: 'the headless trial in the list' });
  const t2 = await api(server, 'GET', `/api/v1/trials/${added}`);
  assert.equal(t2.source, 'api');
  assert.equal(t2.request?.push?.heading_deg ?? -90, -90);

  await page.click('#replay-exit');
  await until(() => page.evaluate(() => window.safefall.replay === null), { what: 'back to live' });
  assert.equal(await page.isVisible('#replay-badge'), false);
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
