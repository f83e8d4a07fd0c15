// Controls reach the server through the WebSocket: the Push button makes the robot fall and the
// status shows the measured fall heading; a strategy change reaches the controller config;
// dragging the robot pushes it; keyboard space pauses.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

const suite = viewerSuite();

const headingGap = (a, b) => Math.abs((((a - b) % 360) + 540) % 360 - 180);

async function setPush(page, { heading_deg, force_N, duration_s, release }) {
  await page.selectOption('#push-kind', 'force');  // a steady force (the default is the actuator)
  await page.fill('#push-heading', String(heading_deg));
  await page.fill('#push-force', String(force_N));
  await page.fill('#push-duration', String(duration_s));
  await page.setChecked('#push-release', release);
}

test('strategy panel changes reach GET /api/v1/controller', { timeout: 120000 }, async () => {
  const { page, context, consoleErrors } = await suite.open();
  await page.selectOption('#support-action', 'lift_right');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/controller')).support_action === 'lift_right',
    { what: 'support_action lift_right on the server' });
  await page.setChecked('#inertia-shaping', true);
  await page.setChecked('#target-none', false);
  await page.fill('#target-heading', '45');
  await page.press('#target-heading', 'Enter');
  await page.locator('#target-heading').dispatchEvent('change');
  const cfg = await until(async () => {
    const c = await api(suite.server, 'GET', '/api/v1/controller');
    return c.inertia_shaping === true && c.target_heading_deg === 45 ? c : null;
  }, { what: 'inertia shaping on, target 45° on the server' });
  assert.equal(cfg.support_action, 'lift_right');
  // The dial sets the target too: a click on its right edge = +90° (the robot's right).
  // In view first: with other fonts (a bare Debian has only DejaVu) the panel can run taller
  // than the window, and a click outside the viewport reaches nothing.
  await page.locator('#target-dial svg').scrollIntoViewIfNeeded();
  const dial = await page.locator('#target-dial svg').boundingBox();
  await page.mouse.click(dial.x + dial.width - 6, dial.y + dial.height / 2);
  await until(async () => (await api(suite.server, 'GET', '/api/v1/controller')).target_heading_deg === 90,
    { what: 'target 90° from the dial' });
  await until(async () => /lift_right.*inertia shaping on.*target 90°/.test(await page.textContent('#controller-config')),
    { what: 'the panel shows the config in force' });
  // Back to auto for the other tests.
  await page.selectOption('#support-action', 'none');
  await page.setChecked('#inertia-shaping', false);
  await until(async () => {
    const c = await api(suite.server, 'GET', '/api/v1/controller');
    return c.support_action === 'none' && c.inertia_shaping === false;
  }, { what: 'support action none' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('Push button makes the robot fall and the status shows the fall heading', { timeout: 180000 }, async () => {
  // No support action, no inertia shaping: the robot falls where the push sends it.
  await api(suite.server, 'PUT', '/api/v1/controller', { support_action: 'none', inertia_shaping: false, enabled: true });
  const { page, context, consoleErrors } = await suite.open();
  await page.click('[data-pose=stand]');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/state')).controller?.phase === 'balancing',
    { what: 'balancing after reset' });
  const trialsBefore = await api(suite.server, 'GET', '/api/v1/trials');
  const nBefore = (Array.isArray(trialsBefore) ? trialsBefore : trialsBefore.trials).length;
  // A steady push from behind until the fall controller triggers (the paper's linear actuator).
  await setPush(page, { heading_deg: 0, force_N: 40, duration_s: 2.0, release: true });
  await page.click('#push-btn');
  // While it acts, the push is visible in the status.
  await until(() => page.evaluate(() => window.safefall.latest?.push?.active || window.safefall.latest?.controller?.phase !== 'balancing'),
    { what: 'push acting or the robot falling' });
  await page.waitForTimeout(300);
  await screenshot(page, 'push_falling');
  // The robot falls, the trial is recorded, the status shows predicted and measured headings.
  const measured = await until(async () => {
    const v = await page.getAttribute('#last-fall', 'data-measured-heading');
    return v ? Number(v) : null;
  }, { timeout_ms: 60000, what: 'measured fall heading in the status' });
  const text = await page.textContent('#last-fall');
  assert.match(text, /measured fall heading -?\d+\.\d° \(/);
  assert.match(text, /Predicted: /);
  assert.match(text, /Time to fall: /);
  assert.match(text, /Objects hit: /);
  assert.match(await page.textContent('#st-phase'), /fallen|acting|falling/);
  const list = await api(suite.server, 'GET', '/api/v1/trials');
  const trials = Array.isArray(list) ? list : list.trials;
  assert.ok(trials.length > nBefore, 'no new trial on the server');
  const newest = trials[0];
  assert.equal(newest.source, 'live');
  assert.ok(Math.abs(newest.fall_heading_deg - measured) < 0.05, `status ${measured} vs server ${newest.fall_heading_deg}`);
  // Pushed from behind with no action: it falls forward-ish.
  assert.ok(headingGap(measured, 0) < 60, `forward push fell toward ${measured}°`);
  // The trial is in the page's list and its CoM track is plotted.
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), newest.id), { what: 'trial in the list' });
  await page.waitForTimeout(500);
  await screenshot(page, 'push_fallen');
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('drag on the robot pushes it in the drag direction; space pauses', { timeout: 120000 }, async () => {
  const { page, context, consoleErrors } = await suite.open();
  await page.click('[data-pose=stand]');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/state')).controller?.phase === 'balancing',
    { what: 'balancing after reset' });
  await page.click('#view-buttons [data-view=top]');
  await page.waitForTimeout(500);
  await setPush(page, { heading_deg: 0, force_N: 5, duration_s: 1.5, release: false });
  // In the top view the robot faces up the screen; its torso is at the canvas centre.
  const box = await page.locator('#scene').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx + 40, cy, { steps: 4 });
  await page.mouse.move(cx + 120, cy, { steps: 6 });  // to the screen's right = the robot's right
  await page.mouse.up();
  const heading = Number(await page.inputValue('#push-heading'));
  assert.ok(headingGap(heading, 90) < 20, `drag to the right gave heading ${heading}°`);
  // The push reached the server (the live state shows it, or it already ended and was recorded).
  const pushed = await until(async () => {
    const p = (await api(suite.server, 'GET', '/api/v1/state')).push;
    return p && p.active ? p : null;
  }, { timeout_ms: 5000, period_ms: 50, what: 'push from the drag acting on the server' });
  assert.ok(Math.abs(pushed.heading_deg - heading) < 1e-6, `server push heading ${pushed.heading_deg} vs ${heading}`);
  assert.equal(pushed.force_N, 5);
  // The push arrow shows while the push acts, and goes away after it.
  await until(() => page.evaluate(() => window.safefall.pushArrowVisible()), { timeout_ms: 3000, what: 'push arrow shown' });
  await screenshot(page, 'drag_push_arrow');
  await until(() => page.evaluate(() => !window.safefall.pushArrowVisible()), { timeout_ms: 10000, what: 'push arrow hidden after the push' });
  // Keyboard: space pauses, space again resumes.
  await page.locator('#scene').focus();
  await page.keyboard.press(' ');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/state')).paused === true, { what: 'paused by space' });
  await until(async () => (await page.textContent('#pause-btn')) === 'Resume', { what: 'Resume button while paused' });
  await page.keyboard.press(' ');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/state')).paused === false, { what: 'resumed by space' });
  // r resets (the last pose), p pushes with the panel's values.
  await page.keyboard.press('r');
  await until(async () => (await page.textContent('#event-log')).includes('reset'), { what: 'reset event after r' });
  await page.fill('#push-heading', '-90');
  await page.locator('#scene').focus();
  await page.keyboard.press('p');
  const byKey = await until(async () => {
    const p = (await api(suite.server, 'GET', '/api/v1/state')).push;
    return p && p.active ? p : null;
  }, { timeout_ms: 5000, period_ms: 50, what: 'push from the p key' });
  assert.equal(byKey.heading_deg, -90);
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
