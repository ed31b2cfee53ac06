// Opens a rendered class report (scripts/class_report.py) from disk in headless Chromium, as a
// teacher would: index.html and every student page. Fails on any page error or console error,
// any request that is not file:, any failed request, any <script> element on a page (every
// student id and detail must arrive as text), and any link of the report that does not lead to
// a file of it. Screenshots (whole pages) of index.html and of one student page go to SHOT_DIR.
//
//   node tests/browser/class_report.mjs REPORT_DIR SHOT_DIR [STUDENT_PAGE]
// STUDENT_PAGE (a file name under REPORT_DIR/students/) picks the page to screenshot; by default
// the one with the most detail (the longest page).
//
// Chromium is launched as tests/browser/check.mjs launches it (that file is a script, not a
// module with exports, so its launch options are repeated here).
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [reportArg, shotArg, studentArg] = process.argv.slice(2);
if (!reportArg || !shotArg) {
  console.error('usage: node tests/browser/class_report.mjs REPORT_DIR SHOT_DIR [STUDENT_PAGE]');
  process.exit(2);
}
const report = path.resolve(reportArg);
const shotDir = path.resolve(shotArg);
const index = path.join(report, 'index.html');
if (!fs.existsSync(index)) {
  console.error(`class report check: ${index} is missing; render it first (scripts/class_report.py ${reportArg})`);
  process.exit(2);
}
const studentDir = path.join(report, 'students');
const students = fs.existsSync(studentDir)
  ? fs.readdirSync(studentDir).filter((f) => f.endsWith('.html')).sort().map((f) => path.join(studentDir, f))
  : [];

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
// Nothing leaves the machine: every request that is not a local one is aborted (and reported).
await context.route(/^(?!(file|data|about|blob):)/, (route) => route.abort('blockedbyclient'));
fs.mkdirSync(shotDir, { recursive: true });

const LATE_ERROR_MS = 300;
const problems = [];
const sizes = new Map();
async function open(file, shot) {
  const rel = path.relative(report, file);
  const complain = (what) => problems.push(`${rel}: ${what}`);
  const page = await context.newPage();
  page.on('request', (r) => {
    if (!/^(file|data|about|blob):/.test(r.url())) complain(`request leaves the machine: ${r.url()}`);
  });
  page.on('requestfailed', (r) => complain(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on('pageerror', (e) => complain(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') complain(`console error: ${m.text()}`); });
  page.on('dialog', (d) => { complain(`a dialog opened: ${d.message()}`); d.dismiss(); });
  await page.goto(pathToFileURL(file).href, { waitUntil: 'load' });
  const facts = await page.evaluate(() => ({
    scripts: document.querySelectorAll('script').length,
    handlers: [...document.querySelectorAll('*')].filter((e) => [...e.attributes].some((a) => a.name.startsWith('on'))).length,
    links: [...document.querySelectorAll('a[href]')].map((a) => a.href),
    title: document.title,
    h1: document.querySelector('h1')?.innerText ?? '',
    height: document.documentElement.scrollHeight,
  }));
  if (facts.scripts) complain(`${facts.scripts} <script> elements: an id or a detail was not escaped`);
  if (facts.handlers) complain(`${facts.handlers} elements with an on… attribute: a detail was not escaped`);
  if (!facts.h1.trim()) complain('no heading');
  for (const href of facts.links) {
    if (!href.startsWith('file:')) { complain(`a link leaves the report: ${href}`); continue; }
    const target = fileURLToPath(href.split('#')[0]);
    if (!fs.existsSync(target)) complain(`broken link: ${href}`);
    else if (path.relative(report, target).startsWith('..')) complain(`a link leads out of the report: ${href}`);
  }
  await page.waitForTimeout(LATE_ERROR_MS);
  if (shot) await page.screenshot({ path: shot, fullPage: true });
  sizes.set(file, facts.height);
  await page.close();
  return facts;
}

const indexFacts = await open(index, path.join(shotDir, 'class_report_index.png'));
const linked = new Set(indexFacts.links.filter((h) => h.includes('/students/')).map((h) => fileURLToPath(h)));
for (const file of students) {
  await open(file, null);
  if (!linked.has(file)) problems.push(`students/${path.basename(file)}: not linked from index.html`);
}
if (linked.size !== students.length) {
  problems.push(`index.html links ${linked.size} student pages, students/ holds ${students.length}`);
}
let chosen = studentArg ? path.join(studentDir, studentArg) : null;
if (!chosen && students.length) chosen = [...students].sort((a, b) => sizes.get(b) - sizes.get(a))[0];
let studentShot = null;
if (chosen) {
  if (!fs.existsSync(chosen)) problems.push(`${studentArg}: no such student page`);
  else {
    studentShot = path.join(shotDir, 'class_report_student.png');
    await open(chosen, studentShot);
  }
}
await browser.close();

console.log(`class report check: index.html and ${students.length} student pages opened from disk; ` +
  `screenshots: ${path.join(shotDir, 'class_report_index.png')}` +
  (studentShot ? `, ${studentShot} (students/${path.basename(chosen)})` : ''));
for (const p of problems) console.log(`  - ${p}`);
console.log(problems.length ? `class report check: ${problems.length} problems` : 'class report check: passed');
process.exit(problems.length ? 1 : 0);
