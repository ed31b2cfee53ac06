// The browser check's own test: a tiny book with one page of each kind of breakage the check
// must catch, and one good page. check.mjs must fail, name each broken page with its problem,
// and pass the good one, whose folded hints (a nested one among them, and code that shows `{{#`
// and `$` on purpose) it must have opened and closed. Run by scripts/check.sh before the check
// of the real book.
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
  'good.html': page('<p>A page with nothing wrong: 5 dollars is not math.</p>' +
    '<details><summary>Hint</summary><p>Write <code>{{#include x.txt}}</code>, or <code>$x$</code>.</p>' +
    '<details><summary>A hint in the hint</summary>Text straight in the details.</details></details>' +
    '<details><summary>Answer</summary><figure><img alt="" width="10" height="10" ' +
    'src="data:image/gif;base64,R0lGODlhAQABAIAAAAAAAP///yH5BAEAAAAALAAAAAABAAEAAAIBRAA7"></figure></details>'),
  'inline-math.html': page('<p>The angle $\\varphi$ was never rendered.</p>'),
  'late-error.html': page('<p>Fine at load.</p>', '<script>setTimeout(() => { throw new Error("thrown after load"); }, 200);</script>'),
  'details-open.html': page('<details open><summary>Answer</summary><p>Shown before anyone asked.</p></details>'),
  'details-empty.html': page('<details><summary>Hint</summary><p></p></details>'),
  'details-raw.html': page('<details><summary>Hint</summary><p>The angle $\\varphi$ is {{#value a.snap "phi"}} rad.</p></details>'),
  'details-shut.html': page('<details><summary>Hint</summary><p>Never to be read.</p></details>',
    '<script>document.querySelector("summary").addEventListener("click", (e) => e.preventDefault());</script>'),
  'details-unfolded.html': page('<style>details::details-content { content-visibility: visible; display: block; }</style>' +
    '<details><summary>Hint</summary><p>Read before it is opened.</p></details>'),
  'details-stuck.html': page('<details><summary>Hint</summary><p>Once open, always open.</p></details>',
    '<script>const d = document.querySelector("details");' +
    'd.addEventListener("toggle", () => { if (!d.open) d.open = true; });</script>'),
  'details-throws.html': page('<details><summary>Hint</summary><p>Opens, then fails.</p></details>',
    '<script>document.querySelector("summary").addEventListener("click", () => { throw new Error("boom"); });' +
    'document.querySelector("details").addEventListener("toggle", () => console.error("toggled badly"));</script>'),
};
// The folded hints of good.html; every other fixture has one.
const GOOD_DETAILS = 3;
for (const [name, text] of Object.entries(pages)) fs.writeFileSync(path.join(html, name), text);

const run = spawnSync('node', [path.join(here, 'check.mjs'), html, path.join(dir, 'shots'), path.join(dir, 'snapshots')], { encoding: 'utf8' });
const out = run.stdout + run.stderr;
const expected = [
  ['inline-math.html', 'raw TeX left in the page text'],
  ['late-error.html', 'page error: thrown after load'],
  ['details-open.html', 'folded "Answer" (details 1 of 1): open when the page loads'],
  ['details-empty.html', 'folded "Hint" (details 1 of 1): opened, its content is empty'],
  ['details-raw.html', 'folded "Hint" (details 1 of 1): opened, raw TeX left in its text: "$\\varphi$"'],
  ['details-raw.html', 'folded "Hint" (details 1 of 1): opened, preprocessor text left in its text: "{{#value a.snap "phi""'],
  ['details-shut.html', 'folded "Hint" (details 1 of 1): a click on its summary did not open it'],
  ['details-unfolded.html', 'folded "Hint" (details 1 of 1): its content shows before it is opened'],
  ['details-stuck.html', 'folded "Hint" (details 1 of 1): closed again, it opened once its toggle handlers ran'],
  ['details-throws.html', 'folded "Hint" (details 1 of 1): the first click threw: Uncaught Error: boom'],
  ['details-throws.html', 'folded "Hint" (details 1 of 1): a toggle handler logged a console error: toggled badly'],
];
const failures = [];
if (run.status !== 1) failures.push(`check.mjs exited ${run.status}, expected 1`);
for (const [name, problem] of expected) {
  if (!out.includes(`${name}: ${problem}`)) failures.push(`not caught: ${name} (${problem})`);
}
if (out.includes('good.html:')) failures.push('the good page was failed');
const folded = Object.keys(pages).filter((n) => n.startsWith('details-')).length + GOOD_DETAILS;
if (!out.includes(`${folded} folded hints and answers checked`)) failures.push(`not ${folded} folded hints checked`);
fs.rmSync(dir, { recursive: true, force: true });
if (failures.length) {
  console.log(out);
  console.log(`browser check self-test FAILED:\n  ${failures.join('\n  ')}`);
  process.exit(1);
}
console.log(`browser check self-test: ${new Set(expected.map(([name]) => name)).size} broken pages caught (${expected.length} problems), ` +
  `the good one passed with its ${GOOD_DETAILS} folded hints`);
