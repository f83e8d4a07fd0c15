// Retakes docs/img/viewer.png (1280×800) from the real server: an object ahead of the robot; a
// headless `none` trial that falls forward onto it; a live `lift_right` fall under the steady
// push (release_on_trigger) that bends to the robot's right and misses it; that trial replayed
// mid-fall with the overlays on, both CoM tracks in the plot.
//
// Usage (from the repo root): SAFEFALL_BIN=build/safefall node web/tests/take_viewer_screenshot.mjs [out.png]
// Not a test (node --test does not pick this name up).

import path from 'node:path';
import { startServer, launchBrowser, openViewer, api, until, repoRoot } from './harness.mjs';

const kOut = path.resolve(process.argv[2] ?? path.join(repoRoot, 'docs', 'img', 'viewer.png'));
const kVase = { name: 'vase', x_m: 0.4, y_m: 0.0, radius_m: 0.08, height_m: 0.3 };
// The steady push of docs/controller.md (1.2× the 8.5 N threshold), from behind.
const kPush = { heading_deg: 0, force_N: 10.2, duration_s: 5, release_on_trigger: true };
const kCamera_m = [-0.75, -0.02, 0.95];
const kCameraTarget_m = [0.3, -0.06, 0.08];
const kReplayAt = 0.85;  // share of the replay shown: the robot mid-fall, turning right

const server = await startServer();
const browser = await launchBrowser();
try {
  await api(server, 'PUT', '/api/v1/objects', { objects: [kVase] });
  const none = await api(server, 'POST', '/api/v1/trials', {
    pose: 'stand', push: kPush, objects: [kVase], max_time_s: 8,
    controller: { support_action: 'none', inertia_shaping: false, target_heading_deg: null, enabled: true },
  });
  console.log(`none: fall ${none.fall_heading_deg}°, hit ${none.objects_hit}`);
  await api(server, 'PUT', '/api/v1/controller', { support_action: 'lift_right', inertia_shaping: false, target_heading_deg: 60, enabled: true });

  const { page, context, consoleErrors } = await openViewer(browser, server);
  await page.fill('#push-heading', String(kPush.heading_deg));
  await page.fill('#push-force', String(kPush.force_N));
  await page.fill('#push-duration', String(kPush.duration_s));
  await page.setChecked('#push-release', true);
  await page.click('#push-btn');
  const live = await until(async () => {
    const r = await api(server, 'GET', '/api/v1/trials');
    return (Array.isArray(r) ? r : r.trials).find((x) => x.source === 'live') ?? null;
  }, { timeout_ms: 30000, what: 'the live lift_right fall' });
  console.log(`live ${live.support_action_used}: fall ${live.fall_heading_deg}°, hit ${live.objects_hit}`);
  await until(() => page.evaluate((id) => window.safefall.trialIds().includes(id), live.id), { what: 'live trial listed' });
  await page.waitForTimeout(500);
  await page.keyboard.press('r');  // stand the live robot up again: clears the live track
  await page.waitForTimeout(500);
  await page.setChecked('#follow', false);
  await page.click(`#trials-table tr[data-id="${live.id}"]`);
  await until(() => page.evaluate(() => window.safefall.replay), { what: 'replay' });
  if (await page.evaluate(() => window.safefall.replay.playing)) await page.click('#replay-play');
  await page.fill('#replay-scrub', String(Math.round(kReplayAt * 1000)));
  // From behind, above: forward goes up into the picture, the robot's right to the right.
  await page.evaluate(([p, t]) => window.safefall.lookAt(p, t), [kCamera_m, kCameraTarget_m]);
  await page.waitForTimeout(1500);
  await page.screenshot({ path: kOut });
  console.log(`wrote ${kOut}; console errors: ${JSON.stringify(consoleErrors)}`);
  await context.close();
} finally {
  await browser.close();
  await server.stop();
}
