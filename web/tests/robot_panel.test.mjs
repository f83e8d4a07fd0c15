// The viewer on a robot backend: `safefall serve --robot` on the fake NAO and the bridge (real
// processes, loopback). The badge names the backend, the Robot panel shows the link and the
// disarmed controller, sim-only controls are disabled with the reason as their tooltip, and the
// E-STOP key (space) reaches the bridge.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { viewerSuite, api, until, repoRoot, serverBin } from './harness.mjs';

// Starts a process and resolves with the first match of `ready` (one group) in its output.
function startProcess(cmd, args, ready, timeout_ms = 60000) {
  return new Promise((resolve, reject) => {
    const proc = spawn(cmd, args, { cwd: repoRoot, stdio: ['ignore', 'pipe', 'pipe'] });
    let log = '';
    const timer = setTimeout(() => { proc.kill('SIGKILL'); reject(new Error(`${cmd} did not start:\n${log}`)); }, timeout_ms);
    const onData = (d) => {
      log += d;
      const m = log.match(ready);
      if (m) {
        clearTimeout(timer);
        resolve({ proc, match: m[1], stop: () => new Promise((r) => { proc.once('exit', r); proc.kill('SIGTERM'); }) });
      }
    };
    proc.stdout.on('data', onData);
    proc.stderr.on('data', (d) => { log += d; });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`${cmd} exited ${code}:\n${log}`)); });
  });
}

let dir, fake, bridge;
// The server starts on the bridge, which runs on the fake NAO: both started first.
const suite = viewerSuite({ server: async () => {
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'safefall-viewer-nao-'));
  const sock = path.join(dir, 'robot.sock');
  fake = await startProcess(serverBin, ['fake-nao', '--socket', sock, '--lockstep'], /control 127\.0\.0\.1:(\d+)/);
  bridge = await startProcess('python3', [path.join(repoRoot, 'bridge', 'safefall_bridge.py'), '--robot', 'v6', '--lola', sock,
    '--listen', '127.0.0.1:0'], /listening on 127\.0\.0\.1:(\d+)/);
  return { extraArgs: ['--robot', `127.0.0.1:${bridge.match}`] };
}, finish: async () => {
  await bridge?.stop();
  await fake?.stop();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
} });

test('robot backend: badge, Robot panel, disabled sim-only controls, E-STOP on space', { timeout: 180000 }, async () => {
  const { page, context, consoleErrors } = await suite.open();
  assert.equal(await page.textContent('#backend-badge'), 'backend: nao');
  // The header speaks of the robot: its clock (no pause or speed) and space as the E-STOP.
  assert.equal(await page.textContent('#space-key-action'), 'E-STOP');
  await until(async () => /^robot t = /.test(await page.textContent('#sim-clock')), { what: 'the robot clock in the header' });
  await page.waitForSelector('#robot-panel:not(.hidden)');
  await until(() => page.evaluate(() => document.getElementById('robot-rows').textContent.includes('connected')),
    { what: 'the link shown as connected' });
  const warnings = await page.textContent('#robot-warnings');
  assert.match(warnings, /disarmed/);
  // A robot runs in real time and is pushed by hand: the controls say so.
  for (const id of ['pause-btn', 'speed', 'push-btn']) {
    assert.equal(await page.isDisabled(`#${id}`), true, id);
  }
  assert.match(await page.getAttribute('#pause-btn', 'title'), /can_pause/);
  assert.match(await page.getAttribute('#push-btn', 'title'), /by hand/);
  await until(async () => (await api(suite.server, 'GET', '/api/v1/robot')).robot.safety === 'active', { what: 'bridge active' });
  await page.click('#scene');
  await page.keyboard.press(' ');
  await until(async () => (await api(suite.server, 'GET', '/api/v1/robot')).robot.safety === 'estop',
    { timeout_ms: 10000, what: 'the bridge in estop after space' });
  await until(() => page.evaluate(() => [...document.querySelectorAll('#robot-warnings li')].some((li) => li.dataset.kind === 'estop')),
    { what: 'the e-stop warning' });
  assert.deepEqual(consoleErrors, []);
  await context.close();
});
