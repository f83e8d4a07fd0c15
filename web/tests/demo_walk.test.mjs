// What a live demo ran into (docs/viewer.md): a headless trial missing from the trials table
// (an older, slower list refresh wrote over the newer one); the CoM-track plot cutting tracks
// and objects off (its equal-scale range was computed for the container, not the plot area)
// and clipping its horizontal axis label; auto's candidates not saying which were shaped, their
// 3D labels on top of each other; a trial where auto chose shaping itself not saying so; the
// push Preset's label alone on its line.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

const suite = viewerSuite();

test('a headless trial stays in the table when an older list refresh answers late', { timeout: 240000 }, async () => {
  // The page's first GET /api/v1/trials is answered with the list as it was then, but only after
  // the headless trial's own refresh: the late, older list must not replace the newer one.
  let release = null;
  let held = false;
  const released = new Promise((resolve) => { release = resolve; });
  const { page, context, consoleErrors } = await suite.open({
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

test('the CoM-track plot stays a true top view with every track and object whole, and its axis label in view, resized to 1920×1080 and 1280×720', { timeout: 300000 }, async () => {
  const vase = { name: 'vase', x_m: 0.45, y_m: 0.3, radius_m: 0.08, height_m: 0.3 };
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [vase] });
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  const trials = [];
  for (const heading_deg of [0, 180, 90]) {
    trials.push(await api(suite.server, 'POST', '/api/v1/trials', {
      pose: 'stand', push: { heading_deg, force_N: 40, duration_s: 0.2 }, objects: [vase], max_time_s: 3,
      controller: { support_action: 'none', inertia_shaping: false, target_heading_deg: null },
    }));
  }
  await until(() => page.evaluate((n) => document.querySelectorAll('#track-legend li[data-id]').length >= n, trials.length),
    { what: 'the trials in the track plot' });
  const points = [];
  for (const t of trials) for (const r of t.com_track) points.push([r[1], r[2]]);
  for (const [dx, dy] of [[1, 0], [-1, 0], [0, 1], [0, -1]]) points.push([vase.x_m + dx * vase.radius_m, vase.y_m + dy * vase.radius_m]);
  // A presenter pauses, then resizes the window (or moves it to the projector): no live point
  // redraws the plot, only the resize does.
  await api(suite.server, 'POST', '/api/v1/sim', { action: 'pause' });
  await page.waitForTimeout(1000);
  for (const [width, height] of [[1920, 1080], [1280, 720]]) {
    await page.setViewportSize({ width, height });
    await page.waitForTimeout(2000);
    const worst = await page.evaluate((pts) => {
      const a = window.safefall.trackPlotArea();
      let w = { out_px: -Infinity };
      for (const [x, y] of pts) {
        const s = window.safefall.trackPlotScreenOf(x, y);
        const out = Math.max(a.left - s.x, s.x - a.right, a.top - s.y, s.y - a.bottom);
        if (out > w.out_px) w = { out_px: out, x, y };
      }
      return { ...w, area: a };
    }, points);
    await screenshot(page, `demo_walk_track_${width}x${height}`);
    assert.ok(worst.out_px <= 1, `${width}×${height}: a track or object point (${worst.x}, ${worst.y}) lies ${worst.out_px.toFixed(1)} px outside the plot area ${JSON.stringify(worst.area)}`);
    // Equal scale (a top view: the fall directions as they are): 0.1 m forward and 0.1 m sideways
    // are as many pixels.
    const px = await page.evaluate(() => {
      const o = window.safefall.trackPlotScreenOf(0, 0);
      const f = window.safefall.trackPlotScreenOf(0.1, 0);
      const l = window.safefall.trackPlotScreenOf(0, 0.1);
      return { forward: Math.hypot(f.x - o.x, f.y - o.y), sideways: Math.hypot(l.x - o.x, l.y - o.y) };
    });
    assert.ok(Math.abs(px.forward - px.sideways) <= 0.02 * px.sideways,
      `${width}×${height}: 0.1 m forward is ${px.forward.toFixed(1)} px, 0.1 m sideways ${px.sideways.toFixed(1)} px (not a true top view)`);
    const axis = await page.evaluate(() => window.safefall.trackAxisLayout());
    assert.ok(axis.left >= axis.canvasLeft && axis.right <= axis.canvasRight,
      `${width}×${height}: the axis label '${axis.label}' (${axis.left.toFixed(0)}–${axis.right.toFixed(0)} px) runs past the canvas (${axis.canvasLeft.toFixed(0)}–${axis.canvasRight.toFixed(0)} px)`);
    assert.match(axis.label, /left.*y \(m\).*right/);
    assert.ok(axis.canvasBottom <= axis.containerBottom + 0.5,
      `${width}×${height}: the plot's canvas (its axis label at the bottom) ends at ${axis.canvasBottom} px, below its box (${axis.containerBottom} px)`);
  }
  assert.deepEqual(consoleErrors, []);
  await context.close();
  await api(suite.server, 'POST', '/api/v1/sim', { action: 'resume' });
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
});

test('every sidebar select sits on the line of its label (Preset was alone on its line); on a desktop every sidebar row is one line (the objects\' Height field, Reset pose\'s last button and the push heading\'s back 180° wrapped)', { timeout: 180000 }, async () => {
  for (const [width, height] of [[1440, 900], [1280, 720], [1920, 1080], [1024, 700]]) {
    const { page, context, consoleErrors } = await suite.open({ width, height });
    const rows = await page.evaluate(() => [...document.querySelectorAll('#sidebar label[for]')]
      .map((l) => [l, document.getElementById(l.htmlFor)])
      .filter(([l, c]) => c && c.tagName === 'SELECT' && l.offsetParent && c.offsetParent)
      .map(([l, c]) => {
        const a = l.getBoundingClientRect(), b = c.getBoundingClientRect(), p = c.closest('.panel').getBoundingClientRect();
        return { id: c.id, label: (a.top + a.bottom) / 2, select: (b.top + b.bottom) / 2, right: b.right, panel: p.right };
      }));
    assert.ok(rows.some((r) => r.id === 'push-preset'), JSON.stringify(rows));
    for (const r of rows) {
      assert.ok(Math.abs(r.label - r.select) < 6, `${width}×${height}: #${r.id} is not on its label's line (label at y ${r.label}, select at y ${r.select})`);
      assert.ok(r.right <= r.panel, `${width}×${height}: #${r.id} runs past its panel (${r.right} > ${r.panel})`);
    }
    // Above 1100 px the sidebar is 340 px wide: each row's items (a label and its field or
    // buttons) on one line, inside the panel (the 300 px sidebar at 1024 px may wrap them).
    if (width > 1100) {
      const wrapped = await page.evaluate(() => [...document.querySelectorAll('#sidebar .row')]
        .filter((row) => row.offsetParent)
        .map((row) => {
          const kids = [...row.children].filter((k) => k.offsetParent).map((k) => k.getBoundingClientRect());
          const panel = row.closest('.panel').getBoundingClientRect();
          return { text: row.textContent.trim().replace(/\s+/g, ' '), tops: kids.map((k) => Math.round(k.top)),
            bottoms: kids.map((k) => Math.round(k.bottom)), right: Math.max(...kids.map((k) => k.right)), panel: panel.right };
        })
        .filter((r) => Math.min(...r.bottoms) <= Math.max(...r.tops) || r.right > r.panel));
      assert.deepEqual(wrapped, [], `${width}×${height}: sidebar rows on more than one line or past the panel`);
    }
    assert.deepEqual(consoleErrors, []);
    await context.close();
  }
});

test('auto among objects: each candidate named (shaped or not) and numbered, labels apart in 3D and top views, shaping chosen by auto shown', { timeout: 300000 }, async () => {
  const objects = [{ name: 'box0', x_m: 0.35, y_m: 0, radius_m: 0.08, height_m: 0.3 }, { name: 'box1', x_m: 0.25, y_m: -0.25, radius_m: 0.08, height_m: 0.3 }];
  await api(suite.server, 'PUT', '/api/v1/objects', { objects });
  await api(suite.server, 'PUT', '/api/v1/controller', { support_action: 'auto', inertia_shaping: false, target_heading_deg: null, enabled: true });
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  await until(() => page.evaluate(() => document.querySelectorAll('#object-list li').length === 2), { what: 'the objects in the page' });
  const before = (await api(suite.server, 'GET', '/api/v1/trials')).trials.length;
  await page.click('#push-btn');  // the paper's push from behind
  const trial = await until(async () => {
    const l = (await api(suite.server, 'GET', '/api/v1/trials')).trials;
    return l.length > before && l[0].source === 'live' ? api(suite.server, 'GET', `/api/v1/trials/${l[0].id}`) : null;
  }, { timeout_ms: 90000, what: 'the live auto fall' });
  assert.ok(trial.plan_candidates.length >= 6, `auto weighed ${trial.plan_candidates.length} candidates`);
  await until(() => page.evaluate((n) => document.querySelectorAll('#candidates-table tbody tr').length === n, trial.plan_candidates.length),
    { what: 'the candidates table' });
  const rows = await page.$$eval('#candidates-table tbody tr', (trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent)));
  const names = rows.map((r) => r[1]);
  assert.equal(new Set(names).size, names.length, `two candidates read the same: ${names.join(' | ')}`);
  trial.plan_candidates.forEach((c, i) => {
    assert.equal(rows[i][0], String(i + 1));
    assert.equal(/\+ shaping/.test(rows[i][1]), !!c.inertia_shaping, `row ${i + 1} '${rows[i][1]}' vs inertia_shaping ${c.inertia_shaping}`);
  });
  const arrows = await page.evaluate(() => window.safefall.candidateArrows());
  assert.deepEqual(arrows.map((a) => a.number), trial.plan_candidates.map((c, i) => i + 1));
  // Whether auto chose shaping itself is said in the table and the status.
  const row = await page.textContent(`#trials-table tr[data-id="${trial.id}"] td[data-col=strategy]`);
  assert.equal(/shaping/.test(row), !!trial.shaping_used, `strategy '${row}', shaping_used ${trial.shaping_used}`);
  assert.equal(/shaping/.test(await page.textContent('#st-action')), !!trial.shaping_used);
  // No two direction labels (no action, predicted, target, candidates) on top of each other.
  for (const [key, view] of [['1', '3D'], ['2', 'top']]) {
    await page.keyboard.press(key);
    await page.waitForTimeout(1500);
    const rects = await page.evaluate(() => window.safefall.directionLabelRects());
    assert.ok(rects.length >= 2, `${view}: labels ${JSON.stringify(rects)}`);
    // The chosen candidate's label carries its predicted clearance ("✔2 0.08 m").
    assert.ok(rects.some((r) => /^✔\d+.* -?\d+\.\d\d m$/.test(r.text)),
      `${view}: no chosen label with its clearance in ${JSON.stringify(rects.map((r) => r.text))}`);
    for (let i = 0; i < rects.length; i++) {
      for (let j = i + 1; j < rects.length; j++) {
        const a = rects[i], b = rects[j];
        const overlap = Math.min(a.right, b.right) - Math.max(a.left, b.left) > 1 && Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 1;
        assert.ok(!overlap, `${view} view: label '${a.text}' ${JSON.stringify(a)} overlaps '${b.text}' ${JSON.stringify(b)}`);
      }
    }
    await screenshot(page, `demo_walk_candidates_${view}`);
  }
  assert.deepEqual(consoleErrors, []);
  await context.close();
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
});

test('place mode: the banner\'s keys are readable; an object placed on the centre line reads y 0.00, not -0.00', { timeout: 180000 }, async () => {
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  await page.keyboard.press('2');  // the exact top view
  await page.setChecked('#place-objects', true);
  await until(() => page.isVisible('#place-banner'), { what: 'the place banner' });
  const keys = await page.$$eval('#place-banner kbd', (ks) => ks.map((k) => ({ text: k.textContent, color: getComputedStyle(k).color, background: getComputedStyle(k).backgroundColor })));
  assert.deepEqual(keys.map((k) => k.text), ['o', 'Esc']);
  for (const k of keys) assert.notEqual(k.color, k.background, `the key '${k.text}' is drawn in its own background colour ${k.color}`);
  // Nothing covers the banner (the first-use hint sat on it before any trial).
  const covered = await page.evaluate(() => {
    const b = document.getElementById('place-banner').getBoundingClientRect();
    for (const el of document.querySelectorAll('#viewport > *:not(#place-banner):not(canvas)')) {
      if (!el.offsetParent || getComputedStyle(el).visibility === 'hidden') continue;
      const r = el.getBoundingClientRect();
      if (Math.min(r.right, b.right) - Math.max(r.left, b.left) > 1 && Math.min(r.bottom, b.bottom) - Math.max(r.top, b.top) > 1) return el.id || el.className;
    }
    return null;
  });
  assert.equal(covered, null, `the place banner is covered by ${covered}`);
  await page.waitForTimeout(800);
  const p = await page.evaluate(() => window.safefall.screenOf([0.35, -0.001, 0]));
  await page.mouse.click(p.x, p.y);
  const note = await until(() => page.evaluate(() => window.safefall.notes.find((n) => n.startsWith('Placed an object')) ?? null), { what: 'the placed note' });
  assert.match(note, /y 0\.00 m/, note);
  await until(() => page.evaluate(() => document.querySelectorAll('#object-list li').length === 1), { what: 'the object listed' });
  assert.doesNotMatch(await page.textContent('#object-list'), /-0\.00/);
  await screenshot(page, 'demo_walk_place_mode');
  assert.deepEqual(consoleErrors, []);
  await context.close();
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
});

test('the Last fall box shows a live fall as soon as its result is read, not after the list reload', { timeout: 240000 }, async () => {
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
  await api(suite.server, 'PUT', '/api/v1/controller', { support_action: 'none', inertia_shaping: false, target_heading_deg: null, enabled: true });
  let holding = false;
  let release = null;
  const released = new Promise((resolve) => { release = resolve; });
  const { page, context, consoleErrors } = await suite.open({
    beforeGoto: (p) => p.route((u) => new URL(u).pathname === '/api/v1/trials', async (route) => {
      if (!holding || route.request().method() !== 'GET') return route.continue();
      await released;  // the list reload is slow (here: held until the test has looked)
      await route.continue();
    }),
  });
  await page.waitForTimeout(1500);  // the page's own first list load is through
  holding = true;
  const before = (await api(suite.server, 'GET', '/api/v1/trials')).trials.length;
  await page.click('#push-btn');
  const trial = await until(async () => {
    const l = (await api(suite.server, 'GET', '/api/v1/trials')).trials;
    return l.length > before ? l[0] : null;
  }, { timeout_ms: 90000, what: 'the live fall' });
  await until(() => page.evaluate((id) => window.safefall.lastFall?.id === id, trial.id),
    { timeout_ms: 20000, what: `the Last fall box on trial ${trial.id} while the list reload is still out` });
  assert.match(await page.textContent('#last-fall'), new RegExp(`trial #${trial.id}\\)`));
  release();
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id), { what: 'then the table' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('the trials table lists the trials as soon as the list arrives, before their tracks are read', { timeout: 180000 }, async () => {
  // A page opened on a server with trials: the rows come with the list (every column is in it);
  // the tracks of the 8 newest (for the plot) take seconds more on a slow machine, and the table
  // stayed empty until the last of them had arrived. Here they are held until the row shows.
  const trial = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 3,
    push: { heading_deg: 90, force_N: 40, duration_s: 0.2 },
    controller: { support_action: 'none', inertia_shaping: false, target_heading_deg: null, enabled: true } });
  let release = null;
  const released = new Promise((resolve) => { release = resolve; });
  const { page, context, consoleErrors } = await suite.open({
    beforeGoto: (p) => p.route((u) => /^\/api\/v1\/trials\/\d+$/.test(new URL(u).pathname), async (route) => {
      await released;
      await route.continue();
    }),
  });
  try {
    await until(() => page.isVisible(`#trials-table tr[data-id="${trial.id}"]`), { timeout_ms: 30000, what: 'the row while its track is held' });
    assert.match(await page.textContent(`#trials-table tr[data-id="${trial.id}"] td[data-col=strategy]`), /^none$/);
  } finally {
    release();
  }
  // Then the plot gets the track.
  await until(async () => (await page.textContent('#track-legend')).includes(`#${trial.id} `), { what: 'the track in the plot\'s legend' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
