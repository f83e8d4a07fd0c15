// Layouts (issue 18, item 8) and the backend badge: at 1024×700 the legend and foot-pressure
// widget do not cover the 3D view (folded, and they fold by the page's own control), the trial
// list sits in one scroll area; on a phone (414×896) the Push control is on the 3D view and
// pushes, nothing scrolls sideways, overlays fold.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

const suite = viewerSuite();

const area = (b) => (b ? b.width * b.height : 0);

test('1024×700: overlays cover little of the 3D view and fold; one scroll area for the trials; backend badge', { timeout: 120000 }, async () => {
  const trial = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 6,
    push: { heading_deg: 0, force_N: 10.2, duration_s: 5, release_on_trigger: true },
    controller: { support_action: 'auto', inertia_shaping: true, target_heading_deg: 45, enabled: true } });
  const { page, context, consoleErrors } = await suite.open({ width: 1024, height: 700 });
  assert.equal(await page.textContent('#backend-badge'), `backend: ${(await api(suite.server, 'GET', '/api/v1/health')).backend}`);
  const view = await page.locator('#viewport').boundingBox();
  assert.ok(view.height >= 330, `3D view only ${view.height} px high`);
  const covered = area(await page.locator('#legend-box').boundingBox()) + area(await page.locator('#fsr-box').boundingBox());
  assert.ok(covered / area(view) < 0.08, `legend + foot pressure cover ${(100 * covered / area(view)).toFixed(0)} % of the view`);
  // They unfold and fold again by their own control.
  await page.click('#legend-box summary');
  assert.equal(await page.getAttribute('#legend-box', 'open'), '');
  await page.click('#legend-box summary');
  assert.equal(await page.getAttribute('#legend-box', 'open'), null);
  // The page itself does not scroll; the trials table is the only scroll area around the rows.
  const scroll = await page.evaluate(() => document.documentElement.scrollHeight - window.innerHeight);
  assert.ok(scroll <= 1, `page scrolls by ${scroll} px`);
  const scrollers = await page.evaluate(() => {
    let n = 0;
    for (let e = document.querySelector('#trials-table'); e; e = e.parentElement) {
      const s = getComputedStyle(e);
      if (/(auto|scroll)/.test(s.overflowY) && e.scrollHeight >= e.clientHeight) n++;
    }
    return n;
  });
  assert.equal(scrollers, 1, `the trial list sits in ${scrollers} nested scroll areas`);
  // Every column of a trial row is readable without scrolling sideways.
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id), { what: 'trial listed' });
  const wrap = await page.locator('#trials-panel .table-wrap').boundingBox();
  for (const col of ['push', 'strategy', 't_fall', 'hit']) {
    const cell = await page.locator(`#trials-table tr[data-id="${trial.id}"] td[data-col=${col}]`).boundingBox();
    assert.ok(cell.x + cell.width <= wrap.x + wrap.width + 1, `${col} cut off at 1024 px: ends at ${cell.x + cell.width}, table at ${wrap.x + wrap.width}`);
  }
  const trials = await page.locator('#trials-panel').boundingBox();
  assert.ok(trials.y + trials.height <= 700 + 1 && trials.width > 380, `trials panel ${JSON.stringify(trials)}`);
  await screenshot(page, 'layout_1024x700');
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('1280×800 and 1366×768 (between the breakpoints): every column of a trial row in view', { timeout: 180000 }, async () => {
  const trial = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 6,
    push: { heading_deg: 0, force_N: 10.2, duration_s: 5, release_on_trigger: true },
    objects: [{ name: 'vase', x_m: 0.35, y_m: 0.0, radius_m: 0.06, height_m: 0.3 }],
    controller: { support_action: 'auto', inertia_shaping: true, target_heading_deg: 45, enabled: true } });
  for (const [width, height] of [[1280, 800], [1366, 768]]) {
    const { page, context, consoleErrors } = await suite.open({ width, height });
    await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id), { what: 'trial listed' });
    const wrap = await page.locator('#trials-panel .table-wrap').boundingBox();
    for (const col of ['push', 'strategy', 't_fall', 'hit']) {
      const cell = await page.locator(`#trials-table tr[data-id="${trial.id}"] td[data-col=${col}]`).boundingBox();
      assert.ok(cell.x + cell.width <= wrap.x + wrap.width + 1, `${col} cut off at ${width} px: ends at ${cell.x + cell.width}, table at ${wrap.x + wrap.width}`);
    }
    await screenshot(page, `layout_${width}x${height}`);
    assert.deepEqual(consoleErrors, []);
    await context.close();
  }
});

test('414×896 phone: Push on the 3D view pushes, no sideways scrolling, overlays folded', { timeout: 120000 }, async () => {
  const { page, context, consoleErrors } = await suite.open({ width: 414, height: 896 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 1, `page scrolls sideways by ${overflow} px`);
  const view = await page.locator('#viewport').boundingBox();
  const fab = await page.locator('#fab-push').boundingBox();
  assert.ok(fab, 'Push button on the 3D view');
  assert.ok(fab.y >= view.y && fab.y + fab.height <= view.y + view.height && fab.y + fab.height <= 896, `Push at ${JSON.stringify(fab)}, view ${JSON.stringify(view)}`);
  assert.ok(fab.width >= 44 && fab.height >= 32, 'a finger-sized button');
  assert.equal(await page.getAttribute('#legend-box', 'open'), null, 'legend folded on a phone');
  assert.equal(await page.getAttribute('#fsr-box', 'open'), null, 'foot pressure folded on a phone');
  await page.tap('#fab-push').catch(() => page.click('#fab-push'));
  await until(async () => {
    const s = await api(suite.server, 'GET', '/api/v1/state');
    return s.push?.active || s.controller.phase !== 'balancing';
  }, { timeout_ms: 5000, period_ms: 50, what: 'the phone push acting' });
  await page.waitForTimeout(500);
  await screenshot(page, 'layout_414x896');
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
