// The browser check of the step-through explorers (issue 14), called by check.mjs for every page
// that inlines a trace. Each explorer is clicked through and driven with the arrow keys: after k
// steps the DOM must show step k of the pinned trace, read here from the snapshot file itself
// (snapshots/NAME.snap), for the first, a middle and the last step; Reset must return to step 0;
// with JavaScript off the page must still show the text trace. One mid-trace screenshot each.
// The B-spline explorer (§5.2) is checked the same way, its rows for its steps, in every case.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const SCRIPTS = 'script.search-explorer, script.maze-explorer, script.bspline-explorer';

// The body of a pinned snapshot: everything after its three header lines.
function snapshotBody(dir, name) {
  const text = fs.readFileSync(path.join(dir, `${name}.snap`), 'utf8');
  return text.split('---\n').slice(2).join('---\n');
}

// What the explorer at `index` shows now, read from the DOM only.
function readGraph(page, index) {
  return page.locator('.explorer').nth(index).evaluate((root) => {
    const nodes = (sel) => [...root.querySelectorAll(sel)].map((e) => e.dataset.node);
    return {
      step: Number(root.dataset.step),
      taken: root.querySelector('.explorer-taken [data-node]')?.dataset.node,
      successors: nodes('.explorer-successors tr[data-node]'),
      frontier: [...root.querySelectorAll('.explorer-frontier li[data-node]')]
        .map((li) => [li.dataset.node, Number(li.dataset.value)]),
      closed: nodes('.explorer-closed li[data-node]'),
      terminal: nodes('.explorer-terminal li[data-node]'),
      path: root.querySelector('.explorer-path')?.textContent || '',
      mapCurrent: nodes('svg .node.is-current'),
      mapFrontier: nodes('svg .node.is-frontier').sort(),
      mapClosed: nodes('svg .node.is-closed').sort(),
    };
  });
}

// The first highlighted row of the text trace that follows the explorer.
function highlightedRow(page, index) {
  return page.locator('.explorer').nth(index).evaluate((root) => {
    let n = root;
    while ((n = n.nextElementSibling) && !n.matches('pre.explorer-text'));
    return n ? n.querySelector('.explorer-row.is-current')?.textContent || '' : null;
  });
}

function expectGraph(t, k) {
  const name = (i) => t.names[i];
  const s = k > 0 ? t.steps[k - 1] : null;
  const frontier = s ? s.frontier : t.initial_frontier;
  const closed = s ? s.closed.map(([n]) => name(n)) : [];
  return {
    step: k,
    taken: name(s ? s.node : t.start),
    successors: s ? s.successors.map((g) => name(g.node)) : [],
    frontier: frontier.map((e) => [name(e.node), e.value]),
    closed,
    terminal: s ? s.terminal.map(name) : [],
    mapCurrent: s && t.layout ? [name(s.node)] : [],
    mapFrontier: t.layout ? [...new Set(frontier.map((e) => name(e.node)))].sort() : [],
    mapClosed: t.layout ? [...new Set(closed)].sort() : [],
  };
}

function readMaze(page, index) {
  return page.locator('.explorer').nth(index).evaluate((root) => ({
    step: Number(root.dataset.step),
    panels: [...root.querySelectorAll('.explorer-panel')].map((p) => {
      const cells = [...p.querySelectorAll('rect.cell')];
      const where = (cls) => cells.flatMap((r, i) => (r.classList.contains(cls) ? [i] : []));
      const cap = p.querySelector('.explorer-caption');
      return { step: Number(cap.dataset.step), expanded: Number(cap.dataset.expanded),
        current: where('is-current'), frontier: where('is-frontier'), closed: where('is-closed'),
        path: p.querySelector('.maze-path').getAttribute('points') !== '' };
    }),
  }));
}

function expectMaze(m, k) {
  return {
    step: k,
    panels: m.runs.map((r) => {
      const j = Math.min(k, r.taken.length);
      const sorted = (a) => [...new Set(a)].sort((x, y) => x - y);
      return { step: j, expanded: j > 0 ? r.expanded[j - 1] : 0,
        current: j > 0 ? [r.taken[j - 1]] : [],
        frontier: sorted(j > 0 ? r.frontier[j - 1] : [m.start]),
        closed: sorted(r.taken.slice(0, j).filter((c) => c !== m.goal)),
        path: j === r.taken.length && r.path !== null };
    }),
  };
}

function readBSpline(page, index) {
  return page.locator('.explorer').nth(index).evaluate((root) => {
    const rows = [...root.querySelectorAll('.bspline-rows li')];
    return {
      step: Number(root.dataset.step),
      rows: rows.length,
      shown: rows.filter((li) => !li.hidden).map((li) => li.textContent),
      current: root.querySelector('.bspline-rows li.is-current')?.textContent ?? null,
      caption: root.querySelector('.bspline-caption').dataset.key,
      curve: root.querySelector('.curve.is-current')?.dataset.key ?? null,
    };
  });
}

function expectBSpline(t, k) {
  const r = k > 0 ? t.rows[k - 1] : null;
  return { step: k, rows: t.rows.length, shown: t.rows.slice(0, k).map((x) => x.text),
    current: r ? r.text : null, caption: r ? r.key : '', curve: r ? r.key : null };
}

const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// k steps in one call inside the page: Next clicked k times, or k ArrowRight keydowns on the
// explorer (the event its handler reads, bubbling as a real one does, so a handler that let it
// through to the book's own arrow keys would still leave the page). One Playwright action per
// step took most of the browser check (search/astar.html alone 52 s, issue 29); the first step
// of every explorer is still taken with real clicks and real key presses.
function clickNext(root, k) {
  return root.evaluate((r, n) => {
    const next = r.querySelector('button[data-act=next]');
    for (let i = 0; i < n; i++) next.click();
  }, k);
}

function pressRight(root, k) {
  return root.evaluate((r, n) => {
    for (let i = 0; i < n; i++) {
      r.dispatchEvent(new KeyboardEvent('keydown', { key: 'ArrowRight', bubbles: true, cancelable: true }));
    }
  }, k);
}

// Checks every explorer of one open page; `complain(text)` records a problem for the page.
export async function checkExplorers(page, { file, snapshots, shotDir, noScript }, complain) {
  const scripts = await page.$$eval(SCRIPTS, (ss) => ss.map((s) => [s.dataset.snapshot, s.dataset.text]));
  const names = scripts.map(([n]) => n);
  if (!names.length) return 0;
  const built = await page.locator('.explorer').count();
  if (built !== names.length) complain(`${names.length} inlined traces but ${built} explorers`);
  const url = page.url();
  for (const [index, name] of names.entries()) {
    const pinned = JSON.parse(snapshotBody(snapshots, name));
    // A B-spline explorer holds several cases and opens on the first; each is checked below.
    const bspline = Array.isArray(pinned);
    let data = bspline ? pinned[0] : pinned;
    const maze = !bspline && 'runs' in data;
    let last = maze ? Math.max(...data.runs.map((r) => r.taken.length)) : bspline ? data.rows.length : data.steps.length;
    const root = page.locator('.explorer').nth(index);
    const check = async (k, how) => {
      const [got, want] = maze
        ? [await readMaze(page, index), expectMaze(data, k)]
        : bspline ? [await readBSpline(page, index), expectBSpline(data, k)]
          : [await readGraph(page, index), expectGraph(data, k)];
      for (const key of Object.keys(want)) {
        if (!same(got[key], want[key])) {
          complain(`${name} after ${how}: ${key} is ${JSON.stringify(got[key])}, the pinned trace has ${JSON.stringify(want[key])}`);
        }
      }
      if (!maze && !bspline) {
        const row = await highlightedRow(page, index);
        const heading = k > 0 ? `step ${String(k).padStart(2)}  take ${data.names[data.steps[k - 1].node]} (` : '';
        if (row === null) complain(`${name}: the explorer found no text trace to highlight`);
        else if (k > 0 ? !row.startsWith(heading) : row !== '') {
          complain(`${name} after ${how}: the text row highlighted is ${JSON.stringify(row)}, expected ${JSON.stringify(heading)}`);
        }
        if (k === last && data.result.path) {
          const p = data.result.path.map((i) => data.names[i]).join(' → ');
          if (!got.path.includes(p)) complain(`${name}: at the last step the path ${p} is not shown`);
        }
      }
    };
    const mid = Math.max(1, Math.floor(last / 2));
    for (const k of [...new Set([1, mid, last])]) {
      await root.locator('button[data-act=reset]').click();
      if (k === 1) await root.locator('button[data-act=next]').click();
      else await clickNext(root, k);
      await check(k, `${k} clicks on Next`);
      if (k === mid) {
        await root.scrollIntoViewIfNeeded();
        await root.screenshot({ path: path.join(shotDir, `explorer-${name.replace(/\.json$/, '')}.png`) });
      }
      await root.locator('button[data-act=reset]').click();
      await check(0, 'Reset');
      await root.focus();
      if (k === 1) await page.keyboard.press('ArrowRight');
      else await pressRight(root, k);
      await check(k, `${k} presses of ArrowRight`);
      if (page.url() !== url) complain(`${name}: ArrowRight left the page for ${page.url()}`);
    }
    await root.locator('button[data-act=reset]').click();
    // The other cases of a B-spline explorer: picking one starts it at step 0, then its middle
    // and last rows by the arrow keys.
    for (const [c, t] of (bspline ? pinned : []).entries()) {
      if (c === 0) continue;
      data = t;
      last = t.rows.length;
      await root.locator(`button[data-case="${c}"]`).click();
      await check(0, `picking case ${c}`);
      for (const k of [Math.max(1, Math.floor(last / 2)), last]) {
        await root.locator('button[data-act=reset]').click();
        await root.focus();
        await pressRight(root, k);
        await check(k, `case ${c}, ${k} presses of ArrowRight`);
      }
    }
    if (bspline) await root.locator('button[data-case="0"]').click();
  }
  // With scripts off there is no explorer, and each text trace is on the page.
  const bare = await noScript.newPage();
  await bare.goto(pathToFileURL(file).href, { waitUntil: 'load' });
  const codes = await bare.$$eval('pre code', (cs) => cs.map((c) => c.textContent));
  if (await bare.locator('.explorer').count()) complain('an explorer appears with JavaScript disabled');
  if (await bare.locator('.explorer-only:visible').count()) complain('prose about an explorer shows with JavaScript disabled');
  for (const [name, text] of scripts) {
    const first = snapshotBody(snapshots, text || name.replace(/\.json$/, '')).split('\n')[0];
    if (!codes.some((c) => c.startsWith(first))) {
      complain(`with JavaScript disabled the text trace of ${name} (${JSON.stringify(first)}) is missing`);
    }
  }
  await bare.close();
  return names.length;
}
