// The book's task preprocessor: a page that shows library code never shows the body of a task's
// function, the student's answer (issue 24, item 5). A function whose doc comment holds the task
// paragraph (`/// **Task** `NAME``, as every row of exercises.toml requires) keeps its doc
// comment and signature, and its body becomes what `scripts/task.sh start NAME` hands out:
//
//     pub fn hamilton<T: Real>(p: &Quat<T>, q: &Quat<T>) -> Quat<T> {
//         // Your turn: task `hamilton_product` (scripts/task.sh start hamilton_product)
//         todo!()
//     }
//
// Only fenced code blocks are touched, and only functions with that doc comment, so code that
// merely shares a name (walls' `clearance`, another `update`) is shown whole. mdBook runs it as
// `[preprocessor.tasks]` (book.toml), after `links`, which puts the included code in the page.
// tests/book/test_tasks_preprocessor.py tests it and holds every task of the table to it.
//
//   node tasks.mjs supports RENDERER   (exit 0: every renderer is supported)
//   node tasks.mjs < [context, book] JSON on stdin  > book JSON on stdout
import fs from 'node:fs';
import { pathToFileURL } from 'node:url';
import { eachChapter } from './values.mjs';

if (process.argv[2] === 'supports') process.exit(0);

const TASK = /^\s*\/\/\/.*\*\*Task\*\* `(\w+)`/;

// The index just after a string, char literal or comment starting at i; i when none starts there.
function skipLiteral(code, i) {
  if (code.startsWith('//', i)) {
    const j = code.indexOf('\n', i);
    return j < 0 ? code.length : j;
  }
  if (code.startsWith('/*', i)) {
    const j = code.indexOf('*/', i + 2);
    return j < 0 ? code.length : j + 2;
  }
  const raw = /^b?r(#*)"/.exec(code.slice(i, i + 40));
  if (raw && !(i > 0 && /\w/.test(code[i - 1]))) {
    const end = '"' + raw[1];
    const j = code.indexOf(end, i + raw[0].length);
    return j < 0 ? code.length : j + end.length;
  }
  if (code[i] === '"') {
    let j = i + 1;
    while (j < code.length && code[j] !== '"') j += code[j] === '\\' ? 2 : 1;
    return j + 1;
  }
  if (code[i] === "'") {
    // A char literal ('{', '\n', '\u{7b}'); otherwise a lifetime ('a), which is not skipped.
    const m = /^'(?:\\(?:x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'])'/.exec(code.slice(i, i + 12));
    if (m) return i + m[0].length;
  }
  return i;
}

// [open, close] of the body of the function whose `fn` starts at `from`: the first `{` outside
// the signature's parentheses and brackets, and its matching `}`; null when there is none (a
// declaration ending in `;`, or code cut off by an anchor).
function bodyRange(code, from) {
  let depth = 0, open = -1;
  for (let i = from; i < code.length;) {
    const j = skipLiteral(code, i);
    if (j !== i) { i = j; continue; }
    const c = code[i];
    if (open < 0) {
      if (c === '(' || c === '[') depth += 1;
      else if (c === ')' || c === ']') depth -= 1;
      else if (c === ';' && depth === 0) return null;
      else if (c === '{' && depth === 0) { open = i; depth = 1; }
    } else if (c === '{') depth += 1;
    else if (c === '}' && (depth -= 1) === 0) return [open, i];
    i += 1;
  }
  return null;
}

// One fenced block's code with every task function's body replaced.
export function blankTasks(code) {
  const lines = code.split(/(?<=\n)/);
  let out = '';
  let i = 0;
  while (i < lines.length) {
    const m = TASK.exec(lines[i]);
    if (!m) { out += lines[i]; i += 1; continue; }
    // The rest of the doc comment and attributes, then the line with `fn`.
    let k = i;
    while (k < lines.length && !/\bfn\s+\w+/.test(lines[k])) k += 1;
    if (k === lines.length) { out += lines[i]; i += 1; continue; }
    const head = lines.slice(i, k).join('');
    const rest = lines.slice(k).join('');
    const range = bodyRange(rest, rest.search(/\bfn\s+\w+/));
    if (!range) { out += lines[i]; i += 1; continue; }
    const indent = /^\s*/.exec(lines[k])[0];
    const blank = `{\n${indent}    // Your turn: task \`${m[1]}\` (scripts/task.sh start ${m[1]})\n${indent}    todo!()\n${indent}}`;
    const after = rest.slice(range[1] + 1);
    out += head + rest.slice(0, range[0]) + blank;
    // Go on with what follows the body, line by line.
    const tail = after.split(/(?<=\n)/);
    const first = tail.shift() ?? '';
    out += first;
    lines.splice(0, lines.length, ...tail);
    i = 0;
  }
  return out;
}

// The page with every fenced block passed through blankTasks.
export function blankPage(content) {
  const out = [];
  let fence = null, block = [];
  for (const line of content.split(/(?<=\n)/)) {
    const open = /^\s*(`{3,}|~{3,})/.exec(line);
    if (fence) {
      if (open && open[1][0] === fence[0] && open[1].length >= fence.length && line.trim() === open[1]) {
        out.push(blankTasks(block.join('')), line);
        fence = null;
        block = [];
      } else {
        block.push(line);
      }
    } else {
      out.push(line);
      if (open) fence = open[1];
    }
  }
  out.push(block.join(''));
  return out.join('');
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  const [, book] = JSON.parse(fs.readFileSync(0, 'utf8'));
  eachChapter(book.items, (ch) => { ch.content = blankPage(ch.content); });
  process.stdout.write(JSON.stringify(book));
}
