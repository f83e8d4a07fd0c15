// The page loads from the real server with no console errors, builds the robot from
// GET /api/v1/model and draws the canvas; it stays usable in a narrow window.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, screenshot, canvasStats, api, until } from './harness.mjs';

const suite = viewerSuite();

test('page loads without console errors and draws the robot', { timeout: 120000 }, async () => {
  const { page, context, consoleErrors } = await suite.open();
  const model = await api(suite.server, 'GET', '/api/v1/model');
  const drawable = model.geoms.filter((g) => g.type !== 'plane' && (g.rgba?.[3] ?? 1) > 0 &&
    !['world', ''].includes(g.body ?? '') && model.bodies.some((b) => b.name === g.body && b.parent));
  // Every robot geom of the model became a mesh.
  const meshes = await page.evaluate(() => window.safefall.meshCount());
  assert.ok(meshes >= drawable.length && meshes > 0, `meshes ${meshes} < robot geoms ${drawable.length}`);
  // The stream poses the robot: the torso stands above the floor.
  const torso = await until(() => page.evaluate(() => window.safefall.bodyPosition('torso')), { what: 'torso pose' });
  assert.ok(torso[2] > 0.15 && torso[2] < 0.6, `torso height ${torso[2]} m`);
  await page.waitForTimeout(1000);
  const stats = await canvasStats(page);
  assert.ok(stats.width > 300 && stats.height > 200, `canvas ${stats.width}×${stats.height}`);
  assert.ok(stats.differFraction > 0.05, `canvas nearly blank: ${JSON.stringify(stats)}`);
  assert.ok(stats.colours > 20, `canvas has few colours: ${JSON.stringify(stats)}`);
  // Status shows the live phase in plain text.
  const phase = await page.textContent('#st-phase');
  assert.match(phase, /balancing|falling|acting|fallen/);
  assert.equal(await page.isVisible('#banner'), false);
  await screenshot(page, 'viewer_1280x800');
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('narrow window: no horizontal scrolling, controls reachable', { timeout: 120000 }, async () => {
  const { page, context, consoleErrors } = await suite.open({ width: 420, height: 860 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 1, `page scrolls horizontally by ${overflow} px`);
  await page.locator('#push-btn').scrollIntoViewIfNeeded();
  assert.ok(await page.isVisible('#push-btn'));
  const box = await page.locator('#scene').boundingBox();
  assert.ok(box.width >= 400 && box.height >= 300, `3D view ${box.width}×${box.height}`);
  await page.locator('#trials-panel').scrollIntoViewIfNeeded();
  assert.ok(await page.isVisible('#track-plot'));
  await screenshot(page, 'viewer_narrow_420');
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('in place mode a click on the floor places an object, dragging moves it (objects op)', { timeout: 120000 }, async () => {
  const { page, context, consoleErrors } = await suite.open();
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
  await until(() => page.evaluate(() => document.getElementById('object-list').textContent.includes('No objects')),
    { what: 'empty object list in the page' });
  await page.click('#view-buttons [data-view=top]');
  await page.uncheck('#follow');
  await page.check('#place-objects');
  await page.waitForTimeout(400);
  // Top view: the screen's up is +x. Click 110 px above the robot: in front of it.
  const box = await page.locator('#scene').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.mouse.click(cx, cy - 110);
  const placed = await until(async () => {
    const o = (await api(suite.server, 'GET', '/api/v1/objects')).objects;
    return o.length === 1 ? o[0] : null;
  }, { what: 'one object on the server' });
  assert.ok(placed.x_m > 0.05 && Math.abs(placed.y_m) < 0.1, `object at ${placed.x_m}, ${placed.y_m}`);
  // Drag it to the robot's right (screen right).
  const from = await page.evaluate((p) => window.safefall.screenOf(p), [placed.x_m, placed.y_m, placed.height_m]);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 60, from.y, { steps: 5 });
  await page.mouse.up();
  const moved = await until(async () => {
    const o = (await api(suite.server, 'GET', '/api/v1/objects')).objects;
    return o.length === 1 && o[0].y_m < placed.y_m - 0.03 ? o[0] : null;
  }, { what: 'object moved to the right' });
  assert.ok(Math.abs(moved.x_m - placed.x_m) < 0.05, `x changed from ${placed.x_m} to ${moved.x_m}`);
  await screenshot(page, 'objects_top_view');
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('the robot profile chooses the sole drawn: the box (ideal) or the curved sole (nao_hardware), whoever changes it', { timeout: 120000 }, async () => {
  const { page, context, consoleErrors } = await suite.open();
  const soles = () => page.evaluate(() => ({ box: window.safefall.hasMesh('l_sole'), curved: window.safefall.hasMesh('l_sole_curved_fl') }));
  assert.deepEqual(await soles(), { box: true, curved: false });
  await page.selectOption('#profile', 'nao_hardware');
  await until(async () => { const s = await soles(); return !s.box && s.curved; }, { what: 'the curved sole drawn' });
  assert.equal((await api(suite.server, 'GET', '/api/v1/profile')).foot_shape, 'curved');
  await page.selectOption('#profile', 'ideal');
  await until(async () => { const s = await soles(); return s.box && !s.curved; }, { what: 'the box sole drawn again' });
  // Another client (a script) changes the profile: the page follows too.
  await api(suite.server, 'PUT', '/api/v1/profile', { profile: 'nao_hardware' });
  await until(async () => { const s = await soles(); return !s.box && s.curved; }, { what: 'the curved sole after PUT /profile' });
  await api(suite.server, 'PUT', '/api/v1/profile', { profile: 'ideal' });
  await until(async () => { const s = await soles(); return s.box && !s.curved; }, { what: 'the box sole after PUT /profile' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
