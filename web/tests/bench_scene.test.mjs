// The viewer as an experiment bench, scene side (issue 18, items 3 and 7), through the page's own
// controls: a plain click on the floor changes nothing; objects are placed in place mode or with
// Shift, undone with Undo / u, and the page says the simulation restarted; the orthographic top
// view puts a click where it is drawn; the help overlay (? / F1) lists every shortcut; step,
// camera-reset, view and replay keys; labelled axes, a scale bar, the robot's L / R feet.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

const suite = viewerSuite();

const objectsOnServer = async () => (await api(suite.server, 'GET', '/api/v1/objects')).objects;

test('objects only in place mode or with Shift; undo; the restart is announced; the top view is orthographic and exact', { timeout: 300000 }, async () => {
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  await page.uncheck('#follow');
  await page.click('#view-buttons [data-view=top]');
  assert.equal(await page.evaluate(() => window.safefall.cameraKind), 'orthographic');
  await page.waitForTimeout(300);
  // A plain click on the floor (e.g. to focus the view) changes nothing.
  const at = (p) => page.evaluate((q) => window.safefall.screenOf(q), p);
  let s = await at([0.37, 0.1, 0]);
  await page.mouse.click(s.x, s.y);
  await page.waitForTimeout(600);
  assert.deepEqual(await objectsOnServer(), [], 'a plain click placed an object');
  // Place mode (key o): the click lands where it is drawn (orthographic: no parallax).
  await page.locator('#scene').focus();
  await page.keyboard.press('o');
  assert.equal(await page.isChecked('#place-objects'), true);
  assert.equal(await page.isVisible('#place-banner'), true);
  await page.mouse.click(s.x, s.y);
  const placed = await until(async () => (await objectsOnServer())[0], { what: 'object placed' });
  assert.ok(Math.hypot(placed.x_m - 0.37, placed.y_m - 0.1) < 0.01, `placed at ${placed.x_m}, ${placed.y_m} (clicked 0.37, 0.10)`);
  await until(() => page.evaluate(() => window.safefall.notes.some((n) => /simulation restarted/.test(n))), { what: 'restart announced' });
  await page.keyboard.press('Escape');
  assert.equal(await page.isChecked('#place-objects'), false);
  // Shift+click places one without the mode.
  s = await at([-0.3, -0.2, 0]);
  await page.keyboard.down('Shift');
  await page.mouse.click(s.x, s.y);
  await page.keyboard.up('Shift');
  await until(async () => (await objectsOnServer()).length === 2, { what: 'second object by Shift+click' });
  await screenshot(page, 'bench_objects_top');
  // Undo (button), then u: back to none.
  await page.click('#objects-undo');
  await until(async () => (await objectsOnServer()).length === 1, { what: 'undo removes the second' });
  await page.locator('#scene').focus();
  await page.keyboard.press('u');
  await until(async () => (await objectsOnServer()).length === 0, { what: 'u removes the first' });
  await until(() => page.isDisabled('#objects-undo'), { what: 'nothing left to undo' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('help overlay lists every shortcut; step, camera, view, follow and replay keys; axes, scale, L/R', { timeout: 480000 }, async () => {
  const trial = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 5,
    push: { heading_deg: 90, force_N: 40, duration_s: 2, release_on_trigger: true } });
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  // ? and F1 open the help; it names every key the page handles; Esc closes it.
  await page.locator('#scene').focus();
  await page.keyboard.press('?');
  assert.equal(await page.isVisible('#help'), true);
  const help = await page.textContent('#help-body');
  for (const k of ['space', 'p', 'r', 's', 'c', '1', '2', '3', '4', 'f', 'o', 'u', 'l', '←', '→', 'Home', 'End', 'Esc', 'F1']) {
    assert.ok(help.includes(k), `help lists ${k}`);
  }
  for (const c of ['drag the robot', 'Shift+click', 'Push panel', 'Fall strategy panel', 'Simulation panel', 'Overlays panel', 'Trials', 'export']) {
    assert.ok(help.includes(c), `help describes ${c}`);
  }
  await screenshot(page, 'bench_help');
  await page.keyboard.press('Escape');
  assert.equal(await page.isVisible('#help'), false);
  await page.keyboard.press('F1');
  assert.equal(await page.isVisible('#help'), true);
  await page.click('#help-close');

  // Step key: while paused, s advances by the step count.
  await page.locator('#scene').focus();
  await page.keyboard.press(' ');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/state')).paused, { what: 'paused' });
  await page.fill('#step-count', '50');
  const t0 = (await api(suite.server, 'GET', '/api/v1/state')).time_s;
  await page.locator('#scene').focus();
  await page.keyboard.press('s');
  const t1 = await until(async () => {
    const t = (await api(suite.server, 'GET', '/api/v1/state')).time_s;
    return t > t0 ? t : null;
  }, { what: 'stepped' });
  const period = (await api(suite.server, 'GET', '/api/v1/profile')).control_period_s;
  assert.ok(Math.abs(t1 - t0 - 50 * period) < 1e-6, `stepped ${t1 - t0} s, want ${50 * period} s`);
  await page.keyboard.press(' ');
  await until(async () => !(await api(suite.server, 'GET', '/api/v1/state')).paused, { what: 'resumed' });

  // Views and camera reset: 2 top (orthographic), 3 front, 1 3D; c back to the start view.
  const start = await page.evaluate(() => window.safefall.cameraPosition());
  await page.keyboard.press('2');
  assert.equal(await page.evaluate(() => window.safefall.cameraKind), 'orthographic');
  await page.keyboard.press('3');
  assert.equal(await page.evaluate(() => window.safefall.view), 'front');
  // Front view: facing the robot, its right foot (R) is on the screen's left.
  await page.waitForTimeout(300);
  const feet = await page.evaluate(() => window.safefall.footLabels());
  assert.deepEqual(feet.map((f) => f.side).sort(), ['L', 'R']);
  const left = feet.find((f) => f.side === 'L'), right = feet.find((f) => f.side === 'R');
  assert.ok(left.p_W[1] > right.p_W[1], `L label at y ${left.p_W[1]}, R at y ${right.p_W[1]}: L must be on the robot's left (+y)`);
  const sl = await page.evaluate((p) => window.safefall.screenOf(p), left.p_W);
  const sr = await page.evaluate((p) => window.safefall.screenOf(p), right.p_W);
  assert.ok(sr.x < sl.x, 'front view: the robot\'s right on the screen\'s left');
  await screenshot(page, 'bench_front_view');
  await page.keyboard.press('c');
  assert.equal(await page.evaluate(() => window.safefall.cameraKind), 'perspective');
  const back = await page.evaluate(() => window.safefall.cameraPosition());
  assert.ok(Math.hypot(back[0] - start[0], back[1] - start[1], back[2] - start[2]) < 0.05, `camera reset to ${back}, started at ${start}`);
  // f toggles follow.
  await page.keyboard.press('f');
  assert.equal(await page.isChecked('#follow'), false);
  await page.keyboard.press('f');
  // Scale bar in metres; in the top view it is exact.
  await page.keyboard.press('2');
  // The camera glides into the top view; the bar becomes exact when it arrives (a slow machine
  // renders few frames of the glide).
  await until(async () => /^\d+(\.\d+)? m$/.test(await page.textContent('#scale-text')),
    { what: 'an exact scale bar in the top view' });
  const bar = await page.locator('#scale-bar .scale-line').boundingBox();
  const L = Number((await page.textContent('#scale-text')).split(' ')[0]);
  const a = await page.evaluate((p) => window.safefall.screenOf(p), [0, 0, 0]);
  const b = await page.evaluate((p) => window.safefall.screenOf(p), [0, -L, 0]);
  assert.ok(Math.abs((b.x - a.x) - bar.width) < 0.06 * bar.width + 4, `scale bar ${bar.width} px for ${L} m, the view draws ${b.x - a.x} px`);
  await page.keyboard.press('1');

  // Replay keys: space plays/pauses the replay (the live simulation keeps running), → one frame.
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id), { what: 'trial listed' });
  await page.click(`#trials-table tr[data-id="${trial.id}"]`);
  await until(() => page.evaluate(() => window.safefall.replay), { what: 'replay' });
  await page.locator('#scene').focus();
  // The replay starts playing once its frames are loaded; space then pauses it.
  await until(() => page.evaluate(() => window.safefall.replay.playing), { what: 'replay playing' });
  await page.keyboard.press(' ');
  await until(async () => (await page.evaluate(() => window.safefall.replay.playing)) === false, { what: 'space pauses the replay' });
  assert.equal((await api(suite.server, 'GET', '/api/v1/state')).paused, false, 'space in a replay must not pause the live simulation');
  await page.keyboard.press('Home');
  const r0 = await page.evaluate(() => window.safefall.replay.t);
  await page.keyboard.press('ArrowRight');
  const r1 = await page.evaluate(() => window.safefall.replay.t);
  assert.ok(Math.abs(r1 - r0 - 1 / 30) < 1e-6, `→ moved ${r1 - r0} s, want one frame (1/30 s)`);
  await page.keyboard.press('Shift+ArrowRight');
  const r2 = await page.evaluate(() => window.safefall.replay.t);
  assert.ok(Math.abs(r2 - r1 - 10 / 30) < 1e-6, `Shift+→ moved ${r2 - r1} s`);
  // The scrubber's own arrow keys move by a frame too.
  await page.focus('#replay-scrub');
  await page.keyboard.press('ArrowLeft');
  assert.ok(Math.abs((await page.evaluate(() => window.safefall.replay.t)) - (r2 - 1 / 30)) < 1e-6, '← on the scrubber');
  await page.keyboard.press('End');
  assert.equal(await page.evaluate(() => window.safefall.replay.t === window.safefall.replay.t1), true);
  await page.locator('#scene').focus();
  await page.keyboard.press('Escape');
  await until(() => page.evaluate(() => window.safefall.replay === null), { what: 'Esc ends the replay' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
