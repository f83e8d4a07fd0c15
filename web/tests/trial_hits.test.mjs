// A headless trial that hits an object says what it hit and where (the object_hit events of the
// result: "vase at (x, y) m, t = … s"), in its toast and in the replay title; Back to live resets
// the replay scrubber; toasts sit above the scale bar, not on it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { viewerSuite, screenshot, api, until } from './harness.mjs';

const kVase = { name: 'vase', x_m: 0.35, y_m: 0.0, radius_m: 0.06, height_m: 0.3 };
const suite = viewerSuite({ prepare: (s) => api(s.server, 'PUT', '/api/v1/objects', { objects: [kVase] }) });

test('a headless trial onto the vase names what it hit and where; Back to live resets the scrubber', { timeout: 240000 }, async () => {
  const { page, context, consoleErrors } = await suite.open();
  await until(() => page.evaluate(() =>
    document.querySelectorAll('#object-list li').length === 1), { what: 'the vase in the page' });
  // The page's defaults: the paper's push (linear actuator from behind), support action none.
  assert.equal(await page.inputValue('#push-preset'), 'paper');
  await page.selectOption('#support-action', 'none');
  await page.setChecked('#inertia-shaping', false);
  await page.click('#trial-btn');
  const note = await until(() => page.evaluate(() => window.safefall.notes.find((n) => n.startsWith('Headless trial #')) ?? null),
    { timeout_ms: 120000, what: 'the headless trial toast' });
  assert.match(note, /objects hit: vase at \(0\.\d\d, -?0\.\d\d\) m, t = \d+\.\d\d s/, note);

  // The toast does not cover the scale bar.
  const boxes = await page.evaluate(() => {
    const t = document.querySelector('#toasts .toast');
    const s = document.getElementById('scale-bar');
    return t ? { toast: t.getBoundingClientRect().toJSON(), scale: s.getBoundingClientRect().toJSON() } : null;
  });
  if (boxes) assert.ok(boxes.toast.bottom <= boxes.scale.top, `toast ${JSON.stringify(boxes.toast)} over the scale bar ${JSON.stringify(boxes.scale)}`);
  await screenshot(page, 'trial_hits_toast');

  const id = Number(note.match(/#(\d+)/)[1]);
  await until(() => page.evaluate((i) => window.safefall.trialIds().includes(i), id), { what: `trial ${id} listed` });
  assert.match(await page.textContent(`#trials-table tr[data-id="${id}"]`), /vase/);
  await page.click(`#trials-table tr[data-id="${id}"]`);
  await until(() => page.evaluate(() => window.safefall.replay), { timeout_ms: 45000, what: 'replay started' });
  assert.match(await page.textContent('#replay-title'), /objects hit: vase at \(0\.\d\d, -?0\.\d\d\) m, t = \d+\.\d\d s/);
  await page.fill('#replay-scrub', '600');
  await screenshot(page, 'trial_hits_replay');
  await page.click('#replay-exit');
  await until(() => page.evaluate(() => !window.safefall.replay), { what: 'back to live' });
  assert.equal(await page.inputValue('#replay-scrub'), '0');
  assert.equal(await page.textContent('#replay-time'), '— s');
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
