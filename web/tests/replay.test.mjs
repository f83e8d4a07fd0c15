// A trial picked from the list replays in 3D: the scrubber moves the CoM track marker and poses
// the robot from the trial's body frames (interpolated between them); play / pause / speed; JSON
// and CSV downloads hold the trial; Back to live returns to the stream.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

let trial;
const suite = viewerSuite({ prepare: async (s) => {
  // A headless trial through the API (does not disturb the live simulation).
  trial = await api(s.server, 'POST', '/api/v1/trials', {
    pose: 'stand',
    push: { heading_deg: 90, force_N: 40, duration_s: 2.0, release_on_trigger: true },
    controller: { support_action: 'none', inertia_shaping: false, target_heading_deg: null, enabled: true },
    max_time_s: 5,
  });
} });

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

test('replay scrubber moves the track marker and the robot, play/pause/speed, downloads, back to live', { timeout: 180000 }, async () => {
  assert.ok(Array.isArray(trial.com_track) && trial.com_track.length > 2, 'trial has a com_track');
  const { page, context, consoleErrors } = await suite.open({ acceptDownloads: true });
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id),
    { what: `trial ${trial.id} in the page's list` });
  await page.click(`#trials-table tr[data-id="${trial.id}"]`);
  const r = await until(() => page.evaluate(() => window.safefall.replay), { timeout_ms: 45000, what: 'replay started' });
  assert.equal(r.id, trial.id);
  assert.equal(await page.isVisible('#replay-badge'), true);
  if (r.playing) await page.click('#replay-play');
  await until(() => page.evaluate(() => window.safefall.replay && !window.safefall.replay.playing), { what: 'replay paused' });

  assert.ok(r.hasFrames, 'the trial carries body frames');
  assert.equal(await page.evaluate(() => window.safefall.robotGhost), false, 'robot drawn solid when replaying frames');

  const probe = () => page.evaluate(() => ({ m: window.safefall.replayMarker(), torso: window.safefall.bodyPosition('torso'), t: window.safefall.replay.t }));
  await page.fill('#replay-scrub', '0');
  await page.waitForTimeout(200);
  const a = await probe();
  const label0 = await page.textContent('#replay-time');
  await screenshot(page, 'replay_start');
  await page.fill('#replay-scrub', '1000');
  await page.waitForTimeout(200);
  const b = await probe();
  await screenshot(page, 'replay_end');
  const first = trial.com_track[0], last = trial.com_track[trial.com_track.length - 1];
  // The marker sits on the trial's CoM at the scrubbed times.
  assert.ok(dist(a.m, first.slice(1)) < 0.01, `marker at start ${a.m} vs com_track ${first}`);
  assert.ok(dist(b.m, last.slice(1)) < 0.01, `marker at end ${b.m} vs com_track ${last}`);
  assert.ok(dist(a.m, b.m) > 0.05, `marker moved only ${dist(a.m, b.m)} m`);
  assert.ok(b.t > a.t);
  assert.notEqual(await page.textContent('#replay-time'), label0);
  // The status panel shows the replayed trial at the scrubbed time, not the live robot (which
  // stands, balancing, with no push): fallen at the end, its push and its fall.
  await until(async () => (await page.textContent('#st-phase')) === 'replay: fallen',
    { what: 'status phase of the replay at its end' });
  assert.match(await page.textContent('#st-push'), /40\.0 N/);
  assert.match(await page.textContent('#sim-clock'), /^replay t = /);
  await page.fill('#replay-scrub', '0');
  await until(async () => (await page.textContent('#st-phase')) === 'replay: balancing',
    { what: 'status phase of the replay at its start' });
  await page.fill('#replay-scrub', '1000');
  // Scrubbing moves the robot: the torso is posed from the trial's first and last frames.
  const torsoAt = (f) => f.bodies.find((q) => q.name === 'torso').pos;
  const frames = trial.frames;
  assert.ok(dist(a.torso, b.torso) > 0.05, `robot moved only ${dist(a.torso, b.torso)} m (start ${a.torso}, end ${b.torso})`);
  assert.ok(dist(a.torso, torsoAt(frames[0])) < 0.002, `torso at start ${a.torso} vs first frame ${torsoAt(frames[0])}`);
  assert.ok(dist(b.torso, torsoAt(frames[frames.length - 1])) < 0.002, `torso at end ${b.torso} vs last frame`);
  // Between two frames the pose is interpolated: scrub to 40 % of the way from frame k to k + 1
  // (in the fall, where the torso moves fast) and compare with the linear blend of the two.
  const k = Math.floor(frames.length * 0.7);
  const tMid = frames[k].t + 0.4 * (frames[k + 1].t - frames[k].t);
  await page.fill('#replay-scrub', String(Math.round(((tMid - r.t0) / (r.t1 - r.t0)) * 1000)));
  await page.waitForTimeout(200);
  const c = await probe();
  assert.ok(c.t > frames[k].t && c.t < frames[k + 1].t, `scrubbed to ${c.t}, between frames ${frames[k].t} and ${frames[k + 1].t}`);
  const f = (c.t - frames[k].t) / (frames[k + 1].t - frames[k].t);
  const blend = torsoAt(frames[k]).map((v, i) => v + (torsoAt(frames[k + 1])[i] - v) * f);
  assert.ok(dist(c.torso, blend) < 0.002, `torso at t=${c.t} ${c.torso} vs interpolated ${blend}`);

  // Play at 0.1× advances slowly (and moves the robot); Pause holds the time.
  await page.selectOption('#replay-speed', '0.1');
  assert.equal(await page.evaluate(() => window.safefall.replay.speed), 0.1);
  await page.fill('#replay-scrub', '300');
  await page.waitForTimeout(100);
  const p0 = await probe();
  const w0 = Date.now();
  await page.click('#replay-play');
  await page.waitForTimeout(1000);
  await page.click('#replay-play');
  const wall_s = (Date.now() - w0) / 1000;
  const p1 = await probe();
  assert.equal(await page.evaluate(() => window.safefall.replay.playing), false);
  assert.ok(p1.t > p0.t, 'playing advances');
  assert.ok(p1.t - p0.t <= 0.1 * wall_s + 0.02, `at 0.1× advanced ${p1.t - p0.t} s in ${wall_s} s of wall time`);
  assert.ok(dist(p0.torso, p1.torso) > 0.001, 'the robot moves while playing');
  await page.waitForTimeout(300);
  assert.equal((await probe()).t, p1.t, 'paused: time holds');

  // Play at 2× from the start runs to the end by itself.
  await page.selectOption('#replay-speed', '2');
  await page.fill('#replay-scrub', '0');
  await page.click('#replay-play');
  await until(() => page.evaluate(() => window.safefall.replay.t >= window.safefall.replay.t1 && !window.safefall.replay.playing),
    { what: 'replay played to the end' });
  assert.ok(dist((await probe()).torso, torsoAt(frames[frames.length - 1])) < 0.002, 'robot at the last frame after playing');

  const [json] = await Promise.all([page.waitForEvent('download'), page.click('#replay-json')]);
  const parsed = JSON.parse(fs.readFileSync(await json.path(), 'utf8'));
  assert.equal(parsed.id, trial.id);
  assert.equal(parsed.com_track.length, trial.com_track.length);
  const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#replay-csv')]);
  const lines = fs.readFileSync(await csv.path(), 'utf8').trim().split('\n');
  assert.match(lines[0], /^# id,source,pose,/);  // the trial's record first (docs/viewer.md)
  assert.match(lines[2], /^t_s,com_x_m,com_y_m,com_z_m/);
  assert.equal(lines.length, 3 + trial.com_track.length);

  // "Run headless trial" runs the panel's push on the server; the result joins the list.
  const before = await page.evaluate(() => window.safefall.trialIds());
  await page.fill('#push-heading', '-90');
  await page.selectOption('#push-kind', 'force');
  await page.fill('#push-force', '40');
  await page.fill('#push-duration', '2');
  await page.setChecked('#push-release', true);
  await page.click('#trial-btn');
  const added = await until(() => page.evaluate((b) => window.safefall.trialIds().find((id) => !b.includes(id)), before),
    { timeout_ms: 90000, what: 'the headless trial in the list' });
  const t2 = await api(suite.server, 'GET', `/api/v1/trials/${added}`);
  assert.equal(t2.source, 'api');
  assert.equal(t2.request?.push?.heading_deg ?? -90, -90);

  await page.click('#replay-exit');
  await until(() => page.evaluate(() => window.safefall.replay === null), { what: 'back to live' });
  assert.equal(await page.isVisible('#replay-badge'), false);
  await until(async () => !(await page.textContent('#st-phase')).startsWith('replay'),
    { what: 'the status panel back on the live robot' });
  // Back to live: the robot follows the stream again (the live robot stands; the replay ended fallen).
  await until(() => page.evaluate(() => {
    const live = window.safefall.latest.bodies.find((q) => q.name === 'torso').pos;
    const shown = window.safefall.bodyPosition('torso');
    return Math.hypot(live[0] - shown[0], live[1] - shown[1], live[2] - shown[2]) < 0.02;
  }), { what: 'the robot posed from the live stream again' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
