// The viewer as an experiment bench, push side (issue 18, items 1, 2 and 4), through the page's
// own controls: the default push is the paper's (the linear actuator's rod from behind, retracted
// at the trigger)
// and the default scene has no object; a push is only made from a standing robot (the API refuses
// one on a fallen robot with 409; the page offers "Reset and push"); the live phase ends with the
// trial; presets; the self-describing trial table and its JSON / CSV export with the same fields.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

const suite = viewerSuite();

const newestLive = async () => (await api(suite.server, 'GET', '/api/v1/trials')).trials.find((t) => t.source === 'live') ?? null;

test('defaults: the paper\'s push, no object; fallen robot → 409 and "Reset and push"; phase ends with the trial', { timeout: 240000 }, async () => {
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  // No object unless the user places one.
  assert.deepEqual((await api(suite.server, 'GET', '/api/v1/objects')).objects, []);
  assert.match(await page.textContent('#object-list'), /No objects/);
  // The default push is the paper's first experiment: the linear actuator's rod from behind
  // (0.1 m/s, stroke 0.2 m, out at most 3 s), retracted at the trigger (docs/reproduction.md).
  assert.equal(await page.inputValue('#push-preset'), 'paper');
  await until(async () => (await page.inputValue('#push-kind')) === 'actuator', { what: 'the actuator as the default kind' });
  assert.equal(await page.inputValue('#push-preset'), 'paper');
  assert.equal(await page.inputValue('#push-heading'), '0');
  assert.equal(await page.inputValue('#push-pose'), 'stand');
  assert.equal(await page.isChecked('#push-release'), true);
  assert.equal(Number(await page.inputValue('#push-speed')), 0.1);
  assert.equal(Number(await page.inputValue('#push-stroke')), 0.2);
  assert.equal(Number(await page.inputValue('#push-duration')), 3);
  assert.equal(await page.isVisible('#push-speed'), true);
  // Each actuator field sits on one line with its label (the stroke input used to wrap below).
  for (const id of ['push-speed', 'push-stroke']) {
    const label = await page.locator(`label[for="${id}"]`).boundingBox();
    const input = await page.locator(`#${id}`).boundingBox();
    assert.ok(Math.abs((label.y + label.height / 2) - (input.y + input.height / 2)) < 6,
      `${id}: label and input on one line (label y ${label.y}, input y ${input.y})`);
  }
  // lift_right, then Push with the defaults: the fall bends toward the robot's right.
  await page.selectOption('#support-action', 'lift_right');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/controller')).support_action === 'lift_right', { what: 'lift_right' });
  assert.equal(await page.textContent('#push-btn'), 'Push');
  // The rod is drawn where the server has it: parked under the floor, then out behind the robot
  // while it pushes, and the status names it.
  assert.ok((await page.evaluate(() => window.safefall.bodyPosition('push_rod')))[2] < 0, 'the rod parked under the floor');
  await page.click('#push-btn');
  await until(async () => {
    const p = await page.evaluate(() => window.safefall.bodyPosition('push_rod'));
    return p[2] > 0.05 && p[0] < 0 && /rod 0\.10 m\/s toward/.test(await page.textContent('#st-push'));
  }, { period_ms: 30, what: 'the rod drawn behind the robot and named in the status' });
  const first = await until(newestLive, { timeout_ms: 60000, what: 'the live trial' });
  assert.equal(first.support_action_used, 'lift_right');
  assert.equal(first.request.push.kind, 'actuator');
  assert.equal(first.request.push.speed_mps, 0.1);
  // The paper: "falls almost to the right"; docs/reproduction.md's lean sweep measures 55° at the
  // controller's default trigger (20° lean; 88° at 10°).
  assert.ok(first.fall_heading_deg > 40, `lift_right under the paper's push fell toward ${first.fall_heading_deg}° (want > 40°)`);
  assert.equal(first.request.push.release_on_trigger, true);
  // The live phase ends with the trial.
  await until(async () => (await page.textContent('#st-phase')) === 'fallen', { timeout_ms: 5000, what: 'phase fallen once the trial is done' });
  // The API refuses a push on the fallen robot, naming the reason; nothing is recorded.
  const r = await fetch(`${suite.server.url}/api/v1/push`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ heading_deg: 0, force_N: 10, duration_s: 1 }) });
  assert.equal(r.status, 409);
  const err = (await r.json()).error;
  assert.equal(err.code, 'conflict');
  assert.equal(err.field, 'reset_first');
  assert.match(err.message, /fell|fallen|falling/);
  // The page offers "Reset and push", says why, and does it: a second trial from standing.
  await until(async () => (await page.textContent('#push-btn')) === 'Reset and push', { what: 'Reset and push offered' });
  assert.match(await page.textContent('#push-note'), /resets it to stand first/);
  await screenshot(page, 'bench_reset_and_push');
  await page.click('#push-btn');
  const second = await until(async () => {
    const t = await newestLive();
    return t && t.id !== first.id ? t : null;
  }, { timeout_ms: 60000, what: 'the second live trial' });
  assert.equal(second.support_action_used, 'lift_right', 'pushed from standing, the strategy acted');
  assert.ok(Math.abs(second.fall_heading_deg - first.fall_heading_deg) < 5, `same push, same fall: ${first.fall_heading_deg}° vs ${second.fall_heading_deg}°`);
  assert.ok(second.time_to_fall_s < 10, `time to fall ${second.time_to_fall_s} s`);
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('preset "single support, from the left" resets into the pose and pushes toward the right', { timeout: 180000 }, async () => {
  await api(suite.server, 'PUT', '/api/v1/controller', { support_action: 'none', inertia_shaping: false, target_heading_deg: null, enabled: true });
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  const before = (await newestLive())?.id ?? 0;
  await page.selectOption('#push-preset', 'single_left');
  assert.equal(await page.inputValue('#push-pose'), 'single_support_left');
  assert.equal(await page.inputValue('#push-heading'), '90');
  assert.equal(await page.textContent('#push-btn'), 'Reset and push');
  await page.click('#push-btn');
  const t = await until(async () => {
    const n = await newestLive();
    return n && n.id !== before ? n : null;
  }, { timeout_ms: 60000, what: 'the single-support trial' });
  assert.equal(t.request.pose, 'single_support_left');
  assert.equal(t.request.push.heading_deg, 90);
  assert.equal(t.request.push.kind, 'actuator');
  assert.equal(t.request.push.speed_mps, 0.6);
  assert.ok(t.fall_heading_deg > 45, `pushed from the left, fell toward ${t.fall_heading_deg}°`);
  assert.equal(await page.evaluate(() => window.safefall.pose), 'single_support_left');
  // Editing a field makes the preset "custom".
  await page.fill('#push-speed', '0.5');
  assert.equal(await page.inputValue('#push-preset'), 'custom');
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('the trial table describes each trial; JSON and CSV export carry the same fields', { timeout: 240000 }, async () => {
  // Two headless trials that differ only in the strategy and the target.
  const push = { heading_deg: 0, force_N: 10.2, duration_s: 5, release_on_trigger: true };
  const a = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', push, max_time_s: 8,
    controller: { support_action: 'auto', inertia_shaping: false, target_heading_deg: 45, enabled: true } });
  const b = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', push, max_time_s: 8,
    controller: { support_action: 'lift_right', inertia_shaping: true, target_heading_deg: null, enabled: true } });
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900, acceptDownloads: true });
  await until(() => page.evaluate((ids) => ids.every((id) => window.safefall.trialIds().includes(id)), [a.id, b.id]), { what: 'both trials listed' });
  const heads = await page.$$eval('#trials-table thead th', (ths) => ths.map((t) => t.textContent));
  for (const h of ['push', 'pose', 'profile', 'strategy', 'target°', 'err°', 'fall°', 'pred°', 't_fall', 'hit']) assert.ok(heads.includes(h), `column ${h} in ${heads}`);
  const row = async (id) => page.$$eval(`#trials-table tr[data-id="${id}"] td`, (tds) => Object.fromEntries(tds.map((td) => [td.dataset.col, td.textContent])));
  const ra = await row(a.id), rb = await row(b.id);
  assert.match(ra.push, /10\.2 N × 5 s → 0°, release/);
  assert.match(ra.id, new RegExp(`^${a.id} api$`));
  assert.equal(ra.pose, 'stand');
  assert.equal(ra.profile, 'ideal');
  assert.equal(ra.strategy, `auto → ${a.support_action_used}${a.shaping_used ? ' + shaping' : ''}`);  // shaping: auto's own choice
  assert.equal(ra.target, '45');
  assert.equal(Number(ra.err), Math.round(Math.abs(((a.fall_heading_deg - 45 + 540) % 360) - 180) * 10) / 10);
  assert.equal(rb.strategy, 'lift_right + shaping');
  assert.equal(rb.target, '—');
  // Columns stay readable: the t_fall and hit columns are inside the table's visible area.
  const wrap = await page.locator('#trials-panel .table-wrap').boundingBox();
  for (const col of ['t_fall', 'hit']) {
    const cell = await page.locator(`#trials-table tr[data-id="${a.id}"] td[data-col=${col}]`).boundingBox();
    assert.ok(cell.x + cell.width <= wrap.x + wrap.width + 1, `${col} cut off: cell ends at ${cell.x + cell.width}, table at ${wrap.x + wrap.width}`);
  }
  await screenshot(page, 'bench_trial_table');
  // Export: the same fields in JSON and CSV.
  const [jd] = await Promise.all([page.waitForEvent('download'), page.click('#trials-json')]);
  const rows = JSON.parse(fs.readFileSync(await jd.path(), 'utf8'));
  const [cd] = await Promise.all([page.waitForEvent('download'), page.click('#trials-csv')]);
  const lines = fs.readFileSync(await cd.path(), 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  assert.deepEqual(header, Object.keys(rows[0]));
  for (const f of ['push_kind', 'push_heading_deg', 'push_force_N', 'push_duration_s', 'push_release_on_trigger', 'pose', 'profile',
    'support_action', 'support_action_used', 'target_heading_deg', 'error_to_target_deg', 'objects_hit']) assert.ok(header.includes(f), `CSV has ${f}`);
  assert.equal(lines.length, 1 + rows.length);
  const ja = rows.find((q) => q.id === a.id);
  assert.equal(ja.support_action, 'auto');
  assert.equal(ja.support_action_used, a.support_action_used);
  assert.equal(ja.push_force_N, 10.2);
  const ca = lines.slice(1).map((l) => l.split(',')).find((c) => Number(c[0]) === a.id);
  assert.equal(ca[header.indexOf('target_heading_deg')], '45');
  assert.equal(ca[header.indexOf('push_release_on_trigger')], 'true');
  // The per-trial CSV (replay) starts with the same record.
  await page.click(`#trials-table tr[data-id="${a.id}"]`);
  await until(() => page.evaluate(() => window.safefall.replay), { what: 'replay' });
  const [td] = await Promise.all([page.waitForEvent('download'), page.click('#replay-csv')]);
  const tl = fs.readFileSync(await td.path(), 'utf8').split('\n');
  assert.equal(tl[0], `# ${header.join(',')}`);
  assert.match(tl[1], /^# /);
  assert.match(tl[2], /^t_s,com_x_m/);
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
