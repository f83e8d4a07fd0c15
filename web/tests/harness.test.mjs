// The harness itself: a browser test that fails leaves no page open for the tests after it
// (viewerSuite closes every page after each test, passed or failed). Runs
// fixtures/failing_page.mjs in its own `node --test` and reads its report.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const fixture = path.join(path.dirname(fileURLToPath(import.meta.url)), 'fixtures', 'failing_page.mjs');

test('a failing browser test\'s page is closed before the next test', { timeout: 180000 }, async () => {
  // Its own run: without NODE_TEST_CONTEXT (set by this runner) it reports as a run of its own.
  const env = { ...process.env };
  delete env.NODE_TEST_CONTEXT;
  const child = spawn(process.execPath, ['--test', '--test-reporter=tap', fixture], { env, stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  child.stdout.on('data', (d) => { out += d; });
  child.stderr.on('data', (d) => { out += d; });
  const code = await new Promise((r) => child.on('exit', r));
  const count = (what) => Number(out.match(new RegExp(`^# ${what} (\\d+)$`, 'm'))?.[1]);
  assert.equal(code, 1, `the fixture's run should fail (its first test):\n${out}`);
  assert.match(out, /not ok 1 - fails on purpose with its page open/, out);
  assert.match(out, /failing on purpose/, out);
  assert.match(out, /^ok 2 - the failed test left no page open$/m, out);
  assert.deepEqual([count('pass'), count('fail')], [1, 1], out);
});
