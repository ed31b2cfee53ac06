// The book's math preprocessor: renders every `$…$` and `$$…$$` of every chapter to KaTeX HTML
// while the book is built, so a page needs KaTeX's CSS and fonts (served from book/src/katex/)
// and no script and no network. mdBook runs it as `[preprocessor.katex]` (see book.toml).
//
// It does what mdbook-katex 0.10.0 did for this book, with the same KaTeX (0.16.4, the npm
// package pinned in tests/browser/package-lock.json, which the browser check already installs):
// the same scan for delimiters (a backslash escapes the next character, code spans and fenced
// code are skipped, `$$` is tried before `$`), the same KaTeX options (HTML output, mhchem
// loaded), newlines of the rendered HTML turned into spaces. One difference, on purpose: a
// formula KaTeX cannot parse stops the build with the chapter and the formula named, instead of
// leaving the raw TeX on the page with a warning.
//
//   node katex.mjs supports RENDERER   (exit 0: every renderer is supported)
//   node katex.mjs < [context, book] JSON on stdin  > book JSON on stdout
import { createRequire } from 'node:module';
import fs from 'node:fs';
import { pathToFileURL } from 'node:url';

const require = createRequire(new URL('../tests/browser/package.json', import.meta.url));
let katex;
try {
  katex = require('katex');
  require('katex/contrib/mhchem');
} catch (e) {
  console.error(`katex preprocessor: cannot load the katex package from tests/browser/node_modules ` +
    `(run scripts/setup.sh, or npm ci in tests/browser): ${e.message}`);
  process.exit(1);
}

if (process.argv[2] === 'supports') process.exit(0);

const BLOCK = '$$', INLINE = '$';
const options = (displayMode) => ({
  displayMode, output: 'html', leqno: false, fleqn: false, throwOnError: true, errorColor: '#cc0000',
  macros: {}, minRuleThickness: -1, maxSize: Infinity, maxExpand: 1000, trust: false,
});

// Splits a chapter into text and math pieces, exactly as mdbook-katex 0.10.0's scanner does
// (src/scan.rs). Every delimiter is ASCII, so UTF-16 indices behave like its byte indices.
export function split(s) {
  const pieces = [];
  let i = 0, checkpoint = 0;
  const pushText = (end) => { if (end > checkpoint) pieces.push({ kind: 'text', src: s.slice(checkpoint, end) }); };
  // Skips a math block opened at i; returns false if it never closes (the rest is then text).
  const delimited = (display) => {
    const delim = display ? BLOCK : INLINE;
    const textEnd = i;
    i += delim.length;
    const begin = i;
    for (;;) {
      const found = s.indexOf(delim, i);
      if (found < 0) return false;
      i = found;
      let escaped = false;
      for (let c = i - 1; s[c] === '\\'; c--) escaped = !escaped;
      if (!escaped) {
        pushText(textEnd);
        pieces.push({ kind: display ? 'display' : 'inline', src: s.slice(begin, i) });
        i += delim.length;
        checkpoint = i;
        return true;
      }
      i += delim.length;
    }
  };
  // Skips a code span or fenced block opened by a run of backticks ending before i.
  const backticks = () => {
    let n = 1;
    for (;;) {
      if (i >= s.length) return false;
      if (s[i] !== '`') break;
      i += 1; n += 1;
    }
    const run = '`'.repeat(n);
    for (;;) {
      const found = s.indexOf(run, i);
      if (found < 0) return false;
      i = found + n;
      if (i >= s.length) return false;
      if (s[i] === '`') {
        i += 1;
        for (;;) {
          if (i >= s.length) return false;
          if (s[i] !== '`') break;
          i += 1;
        }
      } else {
        return true;
      }
    }
  };
  while (i < s.length) {
    const ch = s[i];
    if (s.startsWith(BLOCK, i)) {
      if (!delimited(true)) break;
    } else if (s.startsWith(INLINE, i)) {
      if (!delimited(false)) break;
    } else if (ch === '\\') {
      i += 2;
    } else if (ch === '`') {
      i += 1;
      if (!backticks()) break;
    } else {
      i += 1;
    }
  }
  if (s.length > checkpoint) pieces.push({ kind: 'text', src: s.slice(checkpoint) });
  return pieces;
}

// The chapter's markdown with every formula replaced by its HTML; errors are collected.
export function renderChapter(content, where, errors) {
  return split(content).map((p) => {
    if (p.kind === 'text') return p.src;
    try {
      return katex.renderToString(p.src, options(p.kind === 'display')).replaceAll('\n', ' ');
    } catch (e) {
      const d = p.kind === 'display' ? BLOCK : INLINE;
      errors.push(`${where}: ${d}${p.src}${d}: ${e.message}`);
      return d + p.src + d;
    }
  }).join('');
}

function eachChapter(items, f) {
  for (const item of items) {
    if (item && typeof item === 'object' && item.Chapter) {
      f(item.Chapter);
      eachChapter(item.Chapter.sub_items || [], f);
    }
  }
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  const [, book] = JSON.parse(fs.readFileSync(0, 'utf8'));
  const errors = [];
  eachChapter(book.items, (ch) => {
    ch.content = renderChapter(ch.content, ch.source_path || ch.name, errors);
  });
  if (errors.length) {
    for (const e of errors) console.error(`ERROR katex: ${e}`);
    console.error(`katex preprocessor: ${errors.length} formula(s) failed to render`);
    process.exit(1);
  }
  process.stdout.write(JSON.stringify(book));
}
