// The viewer as an experiment bench, plots and auto (issue 18, items 5 and 6), through the page's
// own controls: after a reset no leftover segment of the CoM ground trace points at the last
// fall; every tick label of the lean/height plot is distinct; each trial its own colour, with a
// line style and its number as a second cue; the legend scrolls; hover readouts; objects and the
// target drawn in the CoM-track plot; the replayed trial highlighted; auto's candidates explained
// (panel + overlay arrows) once the server reports them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

const suite = viewerSuite();

const kPush = { heading_deg: 0, force_N: 10.2, duration_s: 5, release_on_trigger: true };
const kVase = { name: 'vase', x_m: 0.35, y_m: 0.0, radius_m: 0.06, height_m: 0.3 };

test('reset clears the trace (no leftover segment); distinct tick labels; hover readout on the time plot', { timeout: 180000 }, async () => {
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  await page.click('#push-btn');
  await until(async () => (await page.textContent('#st-phase')) === 'fallen', { timeout_ms: 60000, what: 'fallen' });
  await page.waitForTimeout(400);
  const fallen = await page.evaluate(() => window.safefall.latest.com);
  assert.ok(Math.hypot(fallen[0], fallen[1]) > 0.1, 'the CoM moved away');
  await page.locator('#scene').focus();
  await page.keyboard.press('r');
  await until(async () => (await page.textContent('#st-phase')) === 'balancing', { what: 'balancing again' });
  await page.waitForTimeout(1000);
  // Every point of the live trace and the live plot track is near the standing robot now.
  const pts = await page.evaluate(() => {
    const o = window.safefall;
    return { trace: o.traceCount(), live: o.trackLivePoints(), com: o.latest.com };
  });
  assert.ok(pts.trace <= 3, `trace has ${pts.trace} points after the reset (a leftover segment)`);
  assert.ok(pts.live <= 3, `live track has ${pts.live} points after the reset`);
  // Tick labels: no label repeated on any axis of the lean/height plot.
  for (const i of [0, 1, 2]) {
    // The plot redraws as samples arrive: wait until the axis spans at least two ticks, and check
    // the labels of that same drawing (a second read could see the next redraw).
    let labels = [];
    await until(async () => {
      labels = await page.evaluate((k) => window.safefall.timeAxisLabels(k), i);
      return labels.length >= 2;
    }, { what: `axis ${i} ticks` });
    assert.ok(labels.length >= 2, `axis ${i} labels ${labels}`);
    assert.equal(new Set(labels).size, labels.length, `axis ${i} repeats a label: ${labels}`);
  }
  // Hover readout.
  const box = await page.locator('#time-plot .u-over').boundingBox();
  await page.mouse.move(box.x + box.width * 0.7, box.y + box.height / 2);
  await until(async () => /t \d+\.\d+ s · lean/.test(await page.textContent('#time-readout')), { what: 'time plot readout' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('CoM-track plot: a colour per trial + second cue, scrolling legend, hover, objects, target, replay highlight', { timeout: 300000 }, async () => {
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [kVase] });
  await api(suite.server, 'PUT', '/api/v1/controller', { support_action: 'lift_right', inertia_shaping: false, target_heading_deg: 60, enabled: true });
  // Nine trials of one strategy: they must still look different.
  const ids = [];
  for (let i = 0; i < 9; i++) {
    const t = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 6, objects: [kVase],
      push: { ...kPush, heading_deg: -20 + 5 * i },
      controller: { support_action: 'lift_right', inertia_shaping: false, target_heading_deg: 60, enabled: true } });
    ids.push(t.id);
  }
  const { page, context, consoleErrors } = await suite.open({ width: 1024, height: 700 });
  await until(() => page.evaluate((n) => document.querySelectorAll('#track-legend li[data-id]').length >= n, 8), { what: 'legend entries' });
  const legend = await page.$$eval('#track-legend li[data-id]', (lis) => lis.map((li) => ({
    id: Number(li.dataset.id), color: li.querySelector('line').getAttribute('stroke'), dash: li.querySelector('line').getAttribute('stroke-dasharray'), text: li.textContent })));
  const colours = new Set(legend.map((l) => l.color));
  assert.ok(colours.size >= 8, `8 trials of one strategy share colours: ${[...colours]}`);
  assert.ok(legend.every((l) => l.dash), 'lift trials drawn dashed (line style = the action)');
  // The legend scrolls instead of cutting entries.
  const sc = await page.$eval('#track-legend', (e) => ({ sh: e.scrollHeight, ch: e.clientHeight, ov: getComputedStyle(e).overflowY }));
  assert.equal(sc.ov, 'auto');
  assert.ok(sc.sh > sc.ch, `legend fits (${sc.sh} ≤ ${sc.ch}): too few entries to test scrolling`);
  await page.$eval('#track-legend', (e) => { e.scrollTop = e.scrollHeight; });
  assert.ok(await page.$eval('#track-legend', (e) => e.scrollTop > 0), 'legend scrolls');
  // Objects and the target are listed (and drawn) in the plot.
  const ltext = await page.textContent('#track-legend');
  assert.match(ltext, /objects/);
  assert.match(ltext, /target 60°/);
  // The vase is drawn at its place (a point inside its disc, off the grid lines): not background.
  const vp = await page.evaluate(() => window.safefall.trackPlotScreenOf(0.37, 0.025));
  const pixel = await page.evaluate(({ x, y }) => {
    const c = document.querySelector('#track-plot canvas');
    const r = c.getBoundingClientRect();
    const k = c.width / r.width;
    const d = c.getContext('2d').getImageData(Math.round((x - r.left) * k), Math.round((y - r.top) * k), 1, 1).data;
    return [...d];
  }, vp);
  assert.ok(pixel[3] > 50, `nothing drawn at the vase's place: ${pixel}`);
  // Hover readout on a track point: the newest trial's end point.
  const newest = await api(suite.server, 'GET', `/api/v1/trials/${ids[8]}`);
  const end = newest.com_track[newest.com_track.length - 1];
  const ep = await page.evaluate(([x, y]) => window.safefall.trackPlotScreenOf(x, y), [end[1], end[2]]);
  await page.mouse.move(ep.x, ep.y);
  await until(async () => new RegExp(`#${ids[8]} t \\d`).test(await page.textContent('#track-readout')), { what: 'track readout names the trial' });
  // Replay highlights its trial in the legend (others faded) and in the table.
  await page.click(`#trials-table tr[data-id="${ids[8]}"]`);
  await until(() => page.evaluate((id) => document.querySelector(`#track-legend li[data-id="${id}"]`)?.classList.contains('highlight'), ids[8]), { what: 'highlighted' });
  assert.ok(await page.evaluate(() => document.querySelectorAll('#track-legend li.faded').length >= 7));
  assert.equal(await page.getAttribute(`#trials-table tr[data-id="${ids[8]}"]`, 'class'), 'selected');
  await screenshot(page, 'bench_track_plot_1024');
  await page.click('#replay-exit');
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});

test('auto explained: the candidates it weighed, the chosen one highlighted, as overlay arrows', { timeout: 180000 }, async (t) => {
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [kVase] });
  const trial = await api(suite.server, 'POST', '/api/v1/trials', { pose: 'stand', max_time_s: 6, objects: [kVase], push: kPush,
    controller: { support_action: 'auto', inertia_shaping: false, target_heading_deg: null, enabled: true } });
  if (!Array.isArray(trial.plan_candidates)) {
    t.skip('the server does not report auto\'s candidates yet (trial result has no `plan_candidates`)');
    await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
    return;
  }
  assert.ok(trial.plan_candidates.length >= 2, 'auto weighs more than one candidate');
  const { page, context, consoleErrors } = await suite.open({ width: 1440, height: 900 });
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), trial.id), { what: 'listed' });
  await page.click(`#trials-table tr[data-id="${trial.id}"]`);
  await until(() => page.isVisible('#auto-candidates'), { what: 'candidates panel' });
  const rows = await page.$$eval('#candidates-table tbody tr', (trs) => trs.map((tr) => ({ chosen: tr.classList.contains('chosen'), cells: [...tr.children].map((c) => c.textContent) })));
  assert.equal(rows.length, trial.plan_candidates.length);
  const chosen = trial.plan_candidates.find((c) => c.chosen);
  assert.ok(chosen, 'one candidate is chosen');
  const chosenRow = rows.find((r) => r.chosen);
  // Its number (the label of its arrow in 3D), then its action, saying whether it is shaped.
  assert.equal(chosenRow.cells[0], String(trial.plan_candidates.indexOf(chosen) + 1));
  assert.equal(chosenRow.cells[1], `${chosen.action}${chosen.inertia_shaping ? ' + shaping' : ''}${chosen.trusted === false ? ' (untrusted)' : ''}`);
  const arrows = await page.evaluate(() => window.safefall.candidateArrows());
  assert.equal(arrows.length, trial.plan_candidates.filter((c) => Number.isFinite(c.predicted_heading_deg)).length);
  assert.equal(arrows.filter((a) => a.chosen).length, 1);
  await screenshot(page, 'bench_auto_candidates');
  await api(suite.server, 'PUT', '/api/v1/objects', { objects: [] });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
