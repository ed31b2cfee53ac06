// The book's value preprocessor: a number a program computes is never typed into a page's prose,
// nor a word of its answer (a node a trace takes, the step it takes it at); the page names where
// it is pinned, and this preprocessor puts it there while the book is built. mdBook runs it as `[preprocessor.values]` (book.toml), after `links` and before
// `katex`, so a value may also stand inside a formula.
//
//   {{#value PATH "LABEL"}}         the first number after LABEL on the one line of the snapshot's
//                                   body that contains LABEL
//   {{#value PATH "LABEL" 3}}       the 3rd number after LABEL on that line
//   {{#value PATH "LABEL" 3 .1}}    the same, rounded to 1 decimal (`.0`: a whole number)
//   {{#value PATH "LABEL" .2}}      the first number, rounded to 2 decimals
//   {{#value PATH "HEADING" "LABEL" 2}}  the 2nd number after LABEL on the first line after the
//                                   one line containing HEADING that contains LABEL, before the
//                                   next blank line: a row of the table under HEADING
//   {{#value PATH "LABEL" word 2}}  the 2nd word after LABEL on that line (a node name: s17)
//   {{#value PATH "LABEL" before}}  the number nearest before LABEL on that line, `before 2` the
//                                   one before that (the 13 of `step 13  take s14`, LABEL "take s14")
//   {{#value PATH "LABEL" word before 1}}  the word nearest before LABEL
//
// So a sentence about a trace takes its node names and step numbers from the trace as it takes
// its numbers: `A* expands s18 at step {{#value ../../../snapshots/astar_trace.snap "take s18 (parent" before}}`
// reads "A* expands s18 at step 9", and fails the build once no line takes s18.
//
// PATH is relative to the page, as for mdBook's {{#include}}; the body of an insta snapshot is
// what follows its `---` header (a file without that header is all body). LABEL is plain text
// (no `"`), matched exactly and case included, except that a space in it stands for any run of
// spaces (so "roll 10° linear" names a line of a table whose columns are padded). Several lines
// may contain LABEL only if they are identical (a table that repeats a row), since they then name
// the same numbers.
// A number is a token like 12, -15.000000, 1.6e-3 or −0.5, not part of a word (the 4 of `a4`
// is not a number; the 1.1472 of `1.1472i`, an imaginary part, is; so are both ends of 6..8).
// Without rounding the number is shown exactly as the snapshot prints it, sign included; rounded
// (on the printed digits, halves away from zero), a result of -0.0… loses its sign. A word is a
// run of ASCII letters, digits and `_` that starts with a letter and is not glued to a letter,
// digit or `_` before it: s16 of `s16(19.3)`, GOAL of `GOAL,`, a4; not the i of `1.1472i`; a
// word is shown as it is and cannot be rounded. Numbers and words are counted from where LABEL
// ends, or with `before` backwards from where it starts (1: the nearest). References inside code
// spans and fenced code are left as they are, so a page can show the syntax.
//
// The build fails, naming the page, the reference and the fault, when the file is missing, no
// line or more than one line contains LABEL, the line has fewer numbers (words) after (before)
// LABEL than asked, or the reference is malformed (a rounding on a word included).
// tests/book/check_numbers.py applies the same rules (keep the two in step);
// tests/book/test_check_numbers.py tests both.
//
//   node values.mjs supports RENDERER   (exit 0: every renderer is supported)
//   node values.mjs < [context, book] JSON on stdin  > book JSON on stdout
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

if (process.argv[2] === 'supports') process.exit(0);

export const REFERENCE = /\{\{#value\b([^}]*)\}\}/g;
const ARGS = /^\s+(\S+)\s+"([^"]+)"(?:\s+"([^"]+)")?(?:\s+(word))?(?:\s+(before))?(?:\s+(\d+))?(?:\s+\.(\d+))?\s*$/;
// A number not glued to a word: the same pattern as check_numbers.py's SNAPSHOT_NUMBER.
const NUMBER = /(?<!\w)(?:(?<=\.\.)|(?<!\.))[-−]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?=i?(?!\w|\.\d))/gu;
// A word: ASCII letters, digits and _, starting with a letter; check_numbers.py's SNAPSHOT_WORD.
const WORD = /(?<![A-Za-z0-9_])[A-Za-z][A-Za-z0-9_]*/g;

// The body of a snapshot: the lines after insta's `---` … `---` header, or the whole file.
export function body(text) {
  const lines = text.split('\n');
  if (lines[0] === '---') {
    const end = lines.indexOf('---', 1);
    if (end > 0) return { lines: lines.slice(end + 1), first: end + 2 };
  }
  return { lines, first: 1 };
}

// LABEL as a pattern: its text exactly, each run of spaces standing for any run of spaces.
export function labelPattern(label) {
  return new RegExp(label.split(/(\s+)/).map((part, i) => (i % 2 ? '\\s+' : part.replace(/[.*+?^${}()|[\]\\]/g, '\\$&'))).join(''), 'u');
}

// The one line of `lines` (indices `from`…) that contains `label`, lines that are identical
// counting once; `firstOnly`: the first such line before a blank one. Returns { i } or { error }.
function findLine(lines, first, from, label, file, firstOnly) {
  const pattern = labelPattern(label);
  const hits = [];
  for (let i = from; i < lines.length; i++) {
    if (firstOnly && lines[i].trim() === '') break;
    if (pattern.test(lines[i])) {
      hits.push(i);
      if (firstOnly) break;
    }
  }
  if (hits.length === 0) return { error: `no line of ${file} contains "${label}"` };
  if (hits.some((i) => lines[i] !== lines[hits[0]])) {
    const where = hits.slice(0, 5).map((i) => first + i).join(', ');
    return { error: `${hits.length} lines of ${file} contain "${label}" (lines ${where}${hits.length > 5 ? ', …' : ''}): make the label longer, or name the table first ("HEADING" "LABEL"), so that it names one line` };
  }
  return { i: hits[0], pattern };
}

// Resolves one reference's argument text (what follows `#value`) for the page in `dir`;
// returns { value } or { error }.
export function resolve(args, dir) {
  const a = ARGS.exec(args);
  if (!a) return { error: 'malformed: write {{#value PATH "LABEL"}} or {{#value PATH "HEADING" "LABEL"}}, optionally followed by `word`, `before`, an index (2) and a rounding (.1), in that order' };
  const [, file, one, two, word, before, index, places] = a;
  const [heading, label] = two === undefined ? [undefined, one] : [one, two];
  const n = index === undefined ? 1 : Number(index);
  const kind = word ? 'word' : 'number';
  if (n < 1) return { error: `the ${kind} index counts from 1` };
  if (word && places !== undefined) return { error: 'a word cannot be rounded: drop the .D' };
  const target = path.resolve(dir, file);
  let text;
  try {
    text = fs.readFileSync(target, 'utf8');
  } catch {
    return { error: `no file ${file} (looked for ${target})` };
  }
  const { lines, first } = body(text);
  let from = 0;
  if (heading !== undefined) {
    const h = findLine(lines, first, 0, heading, file, false);
    if (h.error) return h;
    from = h.i + 1;
  }
  const found = findLine(lines, first, from, label, file, heading !== undefined);
  if (found.error) {
    return heading === undefined ? found : { error: `no line after "${heading}" (before the next blank line) of ${file} contains "${label}"` };
  }
  const line = lines[found.i];
  const m = found.pattern.exec(line);
  const start = m.index + m[0].length;
  const all = [...line.matchAll(word ? WORD : NUMBER)];
  const tokens = before
    ? all.filter((x) => x.index + x[0].length <= m.index).map((x) => x[0]).reverse()
    : all.filter((x) => x.index >= start).map((x) => x[0]);
  if (tokens.length < n) {
    return { error: `line ${first + found.i} of ${file} has ${tokens.length} ${kind}(s) ${before ? 'before' : 'after'} "${label}", not ${n}: ${line.trim()}` };
  }
  const value = tokens[n - 1];
  return { value: places === undefined ? value : roundDecimal(value, Number(places)) };
}

// The number as printed, rounded to `places` decimals on its decimal digits (not through a
// binary float), halves away from zero: 2.5 → 3, -0.25 → -0.3; a result of zero has no sign.
export function roundDecimal(token, places) {
  const sign = /^[-−]/.test(token) ? token[0] : '';
  const [mantissa, exponent = '0'] = token.replace(/^[-−]/, '').split(/[eE]/);
  const [whole, fraction = ''] = mantissa.split('.');
  let digits = whole + fraction;
  let point = whole.length + Number(exponent);
  if (point < 0) { digits = '0'.repeat(-point) + digits; point = 0; }
  if (point > digits.length) digits += '0'.repeat(point - digits.length);
  const rest = digits.slice(point);
  let kept = BigInt((digits.slice(0, point) || '0') + rest.slice(0, places).padEnd(places, '0'));
  if ((rest[places] || '0') >= '5') kept += 1n;
  const s = kept.toString().padStart(places + 1, '0');
  const out = places ? `${s.slice(0, -places)}.${s.slice(-places)}` : s;
  return kept === 0n ? out : sign + out;
}

// Splits markdown into prose and code (fenced blocks and code spans), code left untouched.
export function mapProse(content, f) {
  const out = [];
  let prose = [];
  let fence = null;
  const flush = () => {
    if (!prose.length) return;
    const text = prose.join('');
    const span = /(`+)[\s\S]*?(?<!`)\1(?!`)/g;
    let last = 0, m;
    while ((m = span.exec(text))) {
      out.push(f(text.slice(last, m.index)), m[0]);
      last = m.index + m[0].length;
    }
    out.push(f(text.slice(last)));
    prose = [];
  };
  for (const line of content.split(/(?<=\n)/)) {
    const open = /^\s*(`{3,}|~{3,})/.exec(line);
    if (fence) {
      out.push(line);
      if (open && open[1][0] === fence[0] && open[1].length >= fence.length && line.trim() === open[1]) fence = null;
    } else if (open) {
      flush();
      fence = open[1];
      out.push(line);
    } else {
      prose.push(line);
    }
  }
  flush();
  return out.join('');
}

export function substitute(content, dir, where, errors) {
  return mapProse(content, (text) => text.replace(REFERENCE, (whole, args) => {
    const r = resolve(args, dir);
    if (r.error) {
      errors.push(`${where}: ${whole}: ${r.error}`);
      return whole;
    }
    return r.value;
  }));
}

// Calls f on every chapter of an mdBook book's items, sub-chapters included (tasks.mjs uses it too).
export function eachChapter(items, f) {
  for (const item of items) {
    if (item && typeof item === 'object' && item.Chapter) {
      f(item.Chapter);
      eachChapter(item.Chapter.sub_items || [], f);
    }
  }
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  const [ctx, book] = JSON.parse(fs.readFileSync(0, 'utf8'));
  const src = path.resolve(ctx.root || '.', (ctx.config && ctx.config.book && ctx.config.book.src) || 'src');
  const errors = [];
  eachChapter(book.items, (ch) => {
    if (!ch.source_path) return;
    const dir = path.dirname(path.join(src, ch.source_path));
    ch.content = substitute(ch.content, dir, `book/src/${ch.source_path}`, errors);
  });
  if (errors.length) {
    for (const e of errors) console.error(`ERROR values: ${e}`);
    console.error(`values preprocessor: ${errors.length} reference(s) failed to resolve`);
    process.exit(1);
  }
  process.stdout.write(JSON.stringify(book));
}
