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

test('the trials table at 1280×720 and 1440×900: every column in view, no number parted from its unit, rows of at most 3 lines (they were 4–5 at 1280 px)', { timeout: 240000 }, async () => {
  const vase = { name: 'vase', x_m: 0.35, y_m: 0.0, radius_m: 0.06, height_m: 0.3 };
  const ids = [];
  for (const [push, controller] of [
    [{ kind: 'actuator', heading_deg: 0, speed_mps: 0.1, stroke_m: 0.2, duration_s: 3, release_on_trigger: true },
      { support_action: 'auto', inertia_shaping: true, target_heading_deg: 45, enabled: true }],
    [{ heading_deg: -90, force_N: 10.2, duration_s: 5, release_on_trigger: true },
      { support_action: 'step_right', inertia_shaping: false, target_heading_deg: null, enabled: true }]]) {
    ids.push((await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 6, push, controller, objects: [vase] })).id);
  }
  for (const [width, height, maxLines] of [[1280, 720, 3], [1440, 900, 3]]) {
    const { page, context, consoleErrors } = await suite.open({ width, height });
    await until(() => page.evaluate((want) => want.every((id) => window.safefall.trialIds().includes(id)), ids), { what: 'trials listed' });
    const seen = await page.evaluate((want) => {
      const wrap = document.querySelector('#trials-panel .table-wrap');
      const right = wrap.getBoundingClientRect().right;
      const out = { scroll: wrap.scrollWidth - wrap.clientWidth, cutOff: [], broken: [], rows: [] };
      const lineTops = (range) => new Set([...range.getClientRects()].filter((r) => r.width > 0).map((r) => Math.round(r.top))).size;
      for (const id of want) {
        const tr = document.querySelector(`#trials-table tr[data-id="${id}"]`);
        let lines = 0;  // the row's lines: the most lines of text in one of its cells
        for (const td of tr.querySelectorAll('td')) {
          const all = document.createRange();
          all.selectNodeContents(td);
          lines = Math.max(lines, lineTops(all));
        }
        out.rows.push({ id, lines });
        for (const td of tr.querySelectorAll('td')) {
          if (td.getBoundingClientRect().right > right + 1) out.cutOff.push(td.dataset.col);
          // Each number with its unit (or an arrow with its heading) on one line.
          const nodes = [];
          const walk = document.createTreeWalker(td, NodeFilter.SHOW_TEXT);
          let text = '';
          for (let n = walk.nextNode(); n; n = walk.nextNode()) { nodes.push([n, text.length]); text += n.data; }
          const at = (i) => { const [n, o] = nodes.filter(([, o0]) => o0 <= i).pop(); return [n, i - o]; };
          for (const m of text.matchAll(/(→ )?[-−]?\d+(\.\d+)?( (m\/s|m|s|N)|°)/g)) {
            const r = document.createRange();
            r.setStart(...at(m.index));
            r.setEnd(...at(m.index + m[0].length - 1));
            r.setEnd(r.endContainer, r.endOffset + 1);
            if (lineTops(r) > 1) out.broken.push(`${td.dataset.col}: '${m[0]}'`);
          }
        }
      }
      return out;
    }, ids);
    await screenshot(page, `layout_trials_${width}x${height}`);
    assert.equal(seen.scroll, 0, `${width}×${height}: the table scrolls sideways by ${seen.scroll} px`);
    assert.deepEqual(seen.cutOff, [], `${width}×${height}: columns cut off`);
    assert.deepEqual(seen.broken, [], `${width}×${height}: a line break inside a value`);
    for (const r of seen.rows) assert.ok(r.lines <= maxLines, `${width}×${height}: trial ${r.id}'s row is ${r.lines} lines high (at most ${maxLines})`);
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
