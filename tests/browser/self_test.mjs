// The browser check's own test: a tiny book with one page of each kind of breakage the check
// must catch, and one good page. check.mjs must fail, name each broken page with its problem,
// and pass the good one. Run by scripts/check.sh before the check of the real book.
//
//   node tests/browser/self_test.mjs
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'browser-self-test-'));
const html = path.join(dir, 'html');
fs.mkdirSync(html);
fs.mkdirSync(path.join(dir, 'snapshots'));
const page = (body, script = '') =>
  `<!DOCTYPE html><html><head><meta charset="utf-8"><title>t</title></head><body><main>${body}</main>${script}</body></html>`;
const pages = {
  'good.html': page('<p>A page with nothing wrong: 5 dollars is not math.</p>'),
  'inline-math.html': page('<p>The angle $\\varphi$ was never rendered.</p>'),
  'late-error.html': page('<p>Fine at load.</p>', '<script>setTimeout(() => { throw new Error("thrown after load"); }, 200);</script>'),
};
for (const [name, text] of Object.entries(pages)) fs.writeFileSync(path.join(html, name), text);

const run = spawnSync('node', [path.join(here, 'check.mjs'), html, path.join(dir, 'shots'), path.join(dir, 'snapshots')], { encoding: 'utf8' });
const out = run.stdout + run.stderr;
const expected = [
  ['inline-math.html', 'raw TeX left in the page text'],
  ['late-error.html', 'page error: thrown after load'],
];
const failures = [];
if (run.status !== 1) failures.push(`check.mjs exited ${run.status}, expected 1`);
for (const [name, problem] of expected) {
  if (!out.includes(`${name}: ${problem}`)) failures.push(`not caught: ${name} (${problem})`);
}
if (out.includes('good.html:')) failures.push('the good page was failed');
fs.rmSync(dir, { recursive: true, force: true });
if (failures.length) {
  console.log(out);
  console.log(`browser check self-test FAILED:\n  ${failures.join('\n  ')}`);
  process.exit(1);
}
console.log(`browser check self-test: ${expected.length} broken pages caught, the good one passed`);
