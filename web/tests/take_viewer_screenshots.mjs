// Retakes the screenshot set of docs/viewer.md (docs/img/viewer_1440x900.png, viewer_1024x700.png,
// viewer_414x896.png) from the real server, the paper's first experiment as docs/viewer.md walks
// through it: a vase placed 0.35 m in front of the robot; a headless `none` trial under the
// paper's push (the linear actuator, the viewer's default preset) falls onto it; a live `lift_right` fall with the default push bends to the robot's
// right and misses it; that trial replayed mid-fall with the overlays on, both tracks in the plot.
//
// Usage (from the repo root): SAFEFALL_BIN=build/safefall node web/tests/take_viewer_screenshots.mjs [out_dir]
// Not a test (node --test does not pick this name up).

import path from 'node:path';
import { startServer, launchBrowser, openViewer, api, until, repoRoot } from './harness.mjs';

const kOutDir = path.resolve(process.argv[2] ?? path.join(repoRoot, 'docs', 'img'));
const kVase = { name: 'vase', x_m: 0.35, y_m: 0.0, radius_m: 0.06, height_m: 0.3 };
const kSizes = [[1440, 900], [1024, 700], [414, 896]];
const kReplayAt = 0.8;

const server = await startServer();
const browser = await launchBrowser();
try {
  await api(server, 'PUT', '/api/v1/objects', { objects: [kVase] });
  const none = await api(server, 'POST', '/api/v1/trials', {
    pose: 'stand', push: { kind: 'actuator', heading_deg: 0, speed_mps: 0.1, stroke_m: 0.2, duration_s: 3, release_on_trigger: true }, objects: [kVase], max_time_s: 8,
    controller: { support_action: 'none', inertia_shaping: false, target_heading_deg: null, enabled: true },
  });
  console.log(`none: fall ${none.fall_heading_deg}°, hit ${none.objects_hit}`);
  await api(server, 'PUT', '/api/v1/controller', { support_action: 'lift_right', inertia_shaping: false, target_heading_deg: null, enabled: true });
  let live = null;
  for (const [width, height] of kSizes) {
    const { page, context, consoleErrors } = await openViewer(browser, server, { width, height });
    if (!live) {
      await page.click('#push-btn');  // the default push: the paper's
      live = await until(async () => (await api(server, 'GET', '/api/v1/trials')).trials.find((x) => x.source === 'live') ?? null,
        { timeout_ms: 60000, what: 'the live lift_right fall' });
      console.log(`live ${live.support_action_used}: fall ${live.fall_heading_deg}°, hit ${live.objects_hit}`);
      await page.waitForTimeout(500);
      await page.keyboard.press('r');
      await page.waitForTimeout(500);
    }
    await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), live.id), { what: 'live trial listed' });
    await page.click(`#trials-table tr[data-id="${live.id}"]`);
    await until(() => page.evaluate(() => window.safefall.replay), { what: 'replay' });
    if (await page.evaluate(() => window.safefall.replay.playing)) await page.click('#replay-play');
    await page.fill('#replay-scrub', String(Math.round(kReplayAt * 1000)));
    await page.setChecked('#follow', false);
    await page.evaluate(() => window.safefall.lookAt([-1.1, -0.75, 1.25], [0.28, -0.12, 0.05]));
    await page.waitForTimeout(1500);
    const out = path.join(kOutDir, `viewer_${width}x${height}.png`);
    await page.screenshot({ path: out });
    console.log(`wrote ${out}; console errors: ${JSON.stringify(consoleErrors)}`);
    await context.close();
  }
} finally {
  await browser.close();
  await server.stop();
}
