// Opens every page of the built book from disk in headless Chromium and checks what a reader
// would see: math rendered by KaTeX with its fonts loaded, every image loaded, no code block
// empty, no page error, and no request that leaves the machine; every step-through explorer
// replays its pinned trace (explorers.mjs); every folded hint or answer (<details>) is closed at
// load, opens on a click onto rendered content and closes on a second (details.mjs). Saves a
// screenshot per page (its first screen) and per explorer.
//
//   node tests/browser/check.mjs BOOK_HTML_DIR SCREENSHOT_DIR [SNAPSHOT_DIR]
// SNAPSHOT_DIR defaults to snapshots/ of the project the book was built in (BOOK_HTML_DIR/../../..).
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { checkExplorers } from './explorers.mjs';
import { checkDetails } from './details.mjs';

const [htmlDir, shotDir, snapshotArg] = process.argv.slice(2);
const snapshots = snapshotArg || path.resolve(htmlDir, '..', '..', '..', 'snapshots');
if (!htmlDir || !shotDir) {
  console.error('usage: node check.mjs BOOK_HTML_DIR SCREENSHOT_DIR');
  process.exit(2);
}

// Every page a reader can open from disk; asset folders are skipped, and so is 404.html, which
// links its assets from the server root and only works when served.
function pages(dir) {
  const out = [];
  for (const entry of fs.readdirSync(dir, { withFileTypes: true })) {
    const p = path.join(dir, entry.name);
    if (entry.isDirectory()) {
      if (!['katex', 'fonts', 'css', 'figures', 'FontAwesome'].includes(entry.name)) out.push(...pages(p));
    } else if (entry.name.endsWith('.html') && !['toc.html', '404.html'].includes(entry.name)) {
      out.push(p);
    }
  }
  return out.sort();
}

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
// The same pages with scripts off: what a reader without JavaScript gets (explorers.mjs).
const noScript = await browser.newContext({ viewport: { width: 1200, height: 900 }, javaScriptEnabled: false });
fs.mkdirSync(shotDir, { recursive: true });

// How long a page stays open after its checks, for errors thrown after load (self_test.mjs
// throws one 200 ms after load).
const LATE_ERROR_MS = 500;
// Math that failed to render stays as raw TeX in the text: inline $…$ left by the preprocessor,
// as well as display $$ and TeX commands. The same test for the folded content (details.mjs).
const RAW_TEX = /\$\$|\$[^$\n]+\$|\\begin\{|\\frac\{|\\dot\{?|\\mathbf/;
const problems = new Map();
let mathPages = 0, images = 0, explorers = 0, folded = 0;
const all = pages(htmlDir);
async function checkPage(file) {
  const rel = path.relative(htmlDir, file);
  const page = await context.newPage();
  const complain = (what) => problems.set(rel, [...(problems.get(rel) || []), what]);
  page.on('request', (r) => {
    const url = r.url();
    if (!/^(file|data|about|blob):/.test(url)) complain(`request leaves the machine: ${url}`);
  });
  page.on('requestfailed', (r) => complain(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on('pageerror', (e) => complain(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') complain(`console error: ${m.text()}`); });

  // print.html calls window.print() 100 ms after load; while it prints (headless: some tens of
  // ms, often just as the checks below start, for goto returns late on a busy machine) the page
  // is paused, and a callback into it fails ("The provided callback is no longer runnable", from
  // a TreeWalker's filter in details.mjs): its clicks would be read off a paused page. Printing is
  // not what this check reads, so there it is a no-op.
  if (rel === 'print.html') await page.addInitScript(() => { window.print = () => {}; });
  // print.html holds every chapter (2 MB, 8 inlined traces): on two busy shared cores its load
  // once took over Playwright's default 30 s while explorers were stepped through beside it.
  await page.goto(pathToFileURL(file).href, { waitUntil: 'load', timeout: 120_000 });
  await page.evaluate(() => document.fonts.ready);
  const facts = await page.evaluate((rawTexSource) => {
    const main = document.querySelector('main');
    // Math that failed to render stays as raw TeX in the text (code blocks excluded).
    const prose = main ? [...main.querySelectorAll('p, li, td, blockquote')].map((e) => e.innerText).join('\n') : '';
    return {
      katex: document.querySelectorAll('.katex').length,
      katexErrors: document.querySelectorAll('.katex-error').length,
      rawMath: new RegExp(rawTexSource).test(prose),
      emptyCode: [...document.querySelectorAll('pre code')].filter((c) => c.textContent.trim() === '').length,
      imgs: [...document.querySelectorAll('main img')].map((i) => ({ src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 })),
      fontsLoaded: [...document.fonts].filter((f) => f.family.replaceAll('"', '').startsWith('KaTeX') && f.status === 'loaded').length,
    };
  }, RAW_TEX.source);
  if (facts.katex > 0) {
    mathPages += 1;
    // Which faces a page needs depends on its math ($10^{-10}$ uses only KaTeX_Main), so the
    // check is that at least one KaTeX face was fetched from the book and loaded.
    if (facts.fontsLoaded === 0) complain('KaTeX fonts did not load');
  }
  if (facts.katexErrors) complain(`${facts.katexErrors} formulas failed to render`);
  if (facts.rawMath) complain('raw TeX left in the page text');
  if (facts.emptyCode) complain(`${facts.emptyCode} empty code blocks`);
  for (const img of facts.imgs) {
    images += 1;
    if (!img.ok) complain(`image did not load: ${img.src}`);
  }
  // The folded hints and answers, on the page as loaded (print.html too: it holds them all).
  const opened = await checkDetails(page, RAW_TEX, complain);
  folded += opened;
  if (rel !== 'print.html') {
    // Awaited first: `explorers += await …` would add to a count read before other pages ran.
    const stepped = await checkExplorers(page, { file, snapshots, shotDir, noScript }, complain);
    explorers += stepped;
  }
  // A script error thrown after load (a timer, a handler) is reported by the listener above
  // as long as the page is open: give such errors a moment before the page closes.
  await page.waitForTimeout(LATE_ERROR_MS);
  if (rel !== 'print.html' && rel !== '404.html') {
    const shot = path.join(shotDir, rel.replace(/\.html$/, '.png').replaceAll(path.sep, '__'));
    // The first screen, as a reader opens the page; BROWSER_FULL_SCREENSHOTS=1 takes whole pages
    // (encoding them took about a quarter of this check's time: 131 s against 100 s here).
    await page.screenshot({ path: shot, fullPage: process.env.BROWSER_FULL_SCREENSHOTS === '1' });
  }
  await page.close();
}
// A few pages at a time: each page waits on Chromium's other processes (layout, raster, the
// screenshot encoder) much of the time, so two cores finish the book sooner this way. Every page
// gets the same checks; the report below lists them in page order.
const jobs = Math.max(1, Number(process.env.BROWSER_CHECK_JOBS) || 3);
let next = 0;
await Promise.all(Array.from({ length: Math.min(jobs, all.length) }, async () => {
  while (next < all.length) await checkPage(all[next++]);
}));
await browser.close();

console.log(`browser check: ${all.length} pages, ${mathPages} with math, ${images} images, ` +
  `${explorers} explorers stepped through, ${folded} folded hints and answers checked; screenshots in ${shotDir}`);
for (const rel of all.map((f) => path.relative(htmlDir, f))) {
  for (const p of problems.get(rel) || []) console.log(`  - ${rel}: ${p}`);
}
console.log(`pages: ${all.length - problems.size} passed, ${problems.size} failed`);
process.exit(problems.size ? 1 : 0);
