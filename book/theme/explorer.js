// Step-through explorers (issue 14). A page holds the pinned JSON inline, `<script
// type="application/json" class="search-explorer">` (a search on the course map),
// `class="maze-explorer"` (grid mazes) or `class="bspline-explorer"` (§5.2, the Cox–de Boor
// trees), next to the static text; this script turns each one into an explorer with Previous /
// Next / Play / Reset. It replays what Rust computed and decides
// nothing: every node, set, value and text row shown comes from the JSON. With scripts off the
// page keeps its text trace. The JSON is inlined (an mdBook include) because Chromium refuses
// fetch() of file:// URLs, and the book must work from disk.
(function () {
  'use strict';
  const SVG = 'http://www.w3.org/2000/svg';

  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    for (const c of children) e.append(c);
    return e;
  }
  function svg(tag, attrs) {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
    return e;
  }

  // The controls every explorer shares: buttons, arrow keys, Play. `render(k)` draws step k of
  // 0..last; the root carries data-step so a reader's tools (and the browser check) can see it.
  function controls(root, lastStep, render) {
    // `lastStep` is a number, or a function when the explorer can switch to another trace.
    const final = () => (typeof lastStep === 'function' ? lastStep() : lastStep);
    let k = 0, timer = null;
    const count = el('span', { class: 'explorer-count', 'aria-live': 'polite' });
    const button = (act, text, title) => el('button', { type: 'button', 'data-act': act, title }, text);
    const reset = button('reset', 'Reset', 'Back to the start (Home)');
    const prev = button('prev', 'Previous', 'One step back (←)');
    const play = button('play', 'Play', 'Step on by itself');
    const next = button('next', 'Next', 'One step on (→)');
    const go = (to) => {
      const last = final();
      k = Math.max(0, Math.min(last, to));
      root.dataset.step = String(k);
      count.textContent = `step ${k} of ${last}`;
      prev.disabled = k === 0;
      next.disabled = k === last;
      render(k);
    };
    const stop = () => { if (timer) { clearInterval(timer); timer = null; play.textContent = 'Play'; } };
    reset.addEventListener('click', () => { stop(); go(0); });
    prev.addEventListener('click', () => { stop(); go(k - 1); });
    next.addEventListener('click', () => { stop(); go(k + 1); });
    play.addEventListener('click', () => {
      if (timer) return stop();
      if (k === final()) go(0);
      play.textContent = 'Pause';
      timer = setInterval(() => { go(k + 1); if (k === final()) stop(); }, 900);
    });
    root.tabIndex = 0;
    // Handled here, so the book's own arrow keys (previous / next page) do not fire as well.
    root.addEventListener('keydown', (e) => {
      if (e.altKey || e.ctrlKey || e.metaKey) return;
      const to = { ArrowRight: k + 1, ArrowLeft: k - 1, Home: 0, End: final() }[e.key];
      if (to === undefined) return;
      e.preventDefault();
      e.stopPropagation();
      stop();
      go(to);
    });
    root.prepend(el('div', { class: 'explorer-bar' }, reset, prev, play, next, count));
    root.append(el('p', { class: 'explorer-hint' },
      'Keys (click the explorer first): ← and → step, Home goes back to the start, End to the last step.'));
    go.stop = stop;
    return go;
  }

  // The static text trace that belongs to an explorer: the next code block whose text starts
  // with the trace's heading. Its lines become rows the explorer can highlight.
  function textRows(script, title) {
    let node = script;
    while ((node = node.nextElementSibling)) {
      const code = node.matches('pre') ? node.querySelector('code') : null;
      if (code && code.textContent.startsWith(title)) {
        const lines = code.textContent.replace(/\n$/, '').split('\n');
        code.textContent = '';
        const rows = lines.map((line) => el('span', { class: 'explorer-row' }, line + '\n'));
        code.append(...rows);
        node.classList.add('explorer-text');
        return { pre: node, rows };
      }
    }
    return null;
  }

  function highlight(text, ranges) {
    if (!text) return;
    text.rows.forEach((r) => r.classList.remove('is-current'));
    let first = null;
    for (const [a, b] of ranges) {
      for (let i = a; i <= b && i <= text.rows.length; i++) {
        text.rows[i - 1].classList.add('is-current');
        first = first || text.rows[i - 1];
      }
    }
    // Scroll the trace box, not the page.
    // The box is position: relative, so a row's offsetTop is measured from its top.
    if (first) text.pre.scrollTop = first.offsetTop - 8;
  }

  // ---- the course map ----

  function outcomeText(o, container) {
    if (typeof o === 'string') {
      return { New: 'new', Repushed: 'pushed again (older entry superseded)',
        Expanded: 'not added: already expanded' }[o] || o;
    }
    const [kind, v] = Object.entries(o)[0];
    if (kind === 'Improved') return `updated (was g ${v.old_g.toFixed(1)})`;
    if (kind === 'Reopened') return `reopened (was g ${v.old_g.toFixed(1)})`;
    if (kind === 'InFrontier') return `not added: already in the ${container} with g ${v.g.toFixed(1)}`;
    return kind;
  }
  const inserted = (o) => o === 'New' || o === 'Repushed' ||
    (typeof o === 'object' && ('Improved' in o || 'Reopened' in o));

  function graphExplorer(script) {
    const t = JSON.parse(script.textContent);
    const name = (i) => t.names[i];
    const priority = t.container === 'open list';
    // Values print as the text prints them: layers whole, keys with one decimal (the JSON
    // already holds the text's digits).
    const value = (v) => (priority ? v.toFixed(1) : v.toFixed(0));
    const root = el('div', { class: 'explorer search-explorer-ui', role: 'group',
      'aria-label': `Step-through explorer: ${t.title}` });
    script.after(root);
    const text = textRows(root, t.title);

    const body = el('div', { class: 'explorer-body' });
    const state = el('div', { class: 'explorer-state' });
    let nodes = [], edges = [];
    if (t.layout) {
      const L = t.layout, W = 600, s = W / (L.x[1] - L.x[0]), H = (L.y[1] - L.y[0]) * s;
      const X = (p) => (p[0] - L.x[0]) * s, Y = (p) => (L.y[1] - p[1]) * s;
      const map = svg('svg', { class: 'explorer-map', viewBox: `0 0 ${W} ${H.toFixed(1)}`, role: 'img',
        'aria-label': 'the course map' });
      edges = L.edges.map((e) => {
        const [a, b] = [L.positions[e.from], L.positions[e.to]];
        const line = svg('line', { x1: X(a), y1: Y(a), x2: X(b), y2: Y(b), class: 'edge' });
        const label = svg('text', { x: (X(a) + X(b)) / 2, y: (Y(a) + Y(b)) / 2 - 3, class: 'cost' });
        label.textContent = e.cost.toFixed(1);
        map.append(line, label);
        return { e, line };
      });
      nodes = L.positions.map((p, i) => {
        const g = svg('g', { class: 'node', 'data-node': name(i) });
        const c = svg('circle', { cx: X(p), cy: Y(p), r: 9 });
        const label = svg('text', { x: X(p) + 11, y: Y(p) - 8, class: 'name' });
        label.textContent = name(i);
        g.append(c, label);
        map.append(g);
        return g;
      });
      nodes[t.start].classList.add('is-start');
      nodes[t.goal].classList.add('is-goal');
      body.append(map);
    }
    body.append(state);
    root.append(body, el('p', { class: 'explorer-legend' },
      el('span', { class: 'key current' }), 'taken now ',
      el('span', { class: 'key frontier' }), `in the ${t.container} `,
      el('span', { class: 'key closed' }), 'closed ',
      el('span', { class: 'key path' }), 'path found (last step)'));

    const render = (k) => {
      const s = k > 0 ? t.steps[k - 1] : null;
      const frontier = s ? s.frontier : t.initial_frontier;
      const closed = s ? s.closed : [];
      const terminal = s ? s.terminal : [];
      const done = k === t.steps.length;
      const path = done && t.result.path ? t.result.path : [];
      nodes.forEach((g, i) => {
        g.classList.toggle('is-current', !!s && s.node === i);
        g.classList.toggle('is-frontier', frontier.some((f) => f.node === i));
        g.classList.toggle('is-closed', closed.some(([n]) => n === i));
        g.classList.toggle('is-path', path.includes(i));
      });
      const onPath = (a, b) => path.some((n, j) => j > 0 &&
        ((path[j - 1] === a && n === b) || (path[j - 1] === b && n === a)));
      edges.forEach(({ e, line }) => {
        line.classList.toggle('is-path', onPath(e.from, e.to));
        line.classList.toggle('is-taken', !!s && s.parent !== null &&
          ((e.from === s.parent && e.to === s.node) || (e.to === s.parent && e.from === s.node)));
      });

      state.textContent = '';
      const nodeSpan = (i, extra) => el('b', { 'data-node': name(i) }, name(i) + (extra || ''));
      if (!s) {
        state.append(el('p', { class: 'explorer-taken' }, `Before the first step: the ${t.container} holds the start, `,
          nodeSpan(t.start), '.'));
      } else {
        const facts = [`parent ${s.parent === null ? '-' : name(s.parent)}`];
        if (t.value_name === 'layer') facts.push(`layer ${s.layer}`);
        facts.push(`g ${s.g.toFixed(1)}`);
        if (t.value_name === 'h' || t.value_name === 'f') facts.push(`h ${t.heuristic[s.node].toFixed(1)}`);
        if (t.value_name === 'f') facts.push(`f ${s.value.toFixed(1)}`);
        state.append(el('p', { class: 'explorer-taken' }, `Step ${k}: take `, nodeSpan(s.node),
          ` from the ${t.container} (${facts.join(', ')})`, s.goal ? ': the goal, taken and not expanded.' : '.'));
        if (s.successors.length) {
          // Dijkstra's frontier value is g itself: one column for it.
          const both = t.value_name !== 'g';
          const head = el('tr', {}, el('th', {}, 'successor'), el('th', {}, 'g'),
            ...(both ? [el('th', {}, t.value_name)] : []), el('th', {}, 'what happened'));
          const rows = s.successors.map((g) => el('tr', { 'data-node': name(g.node),
            class: inserted(g.outcome) ? 'is-inserted' : '' },
          el('td', {}, name(g.node)), el('td', {}, g.g.toFixed(1)),
          ...(both ? [el('td', {}, value(g.value))] : []),
          el('td', {}, outcomeText(g.outcome, t.container))));
          state.append(el('table', { class: 'explorer-successors' }, el('thead', {}, head), el('tbody', {}, ...rows)));
        }
      }
      const list = (cls, items) => {
        const ol = el('ol', { class: `explorer-list ${cls}` }, ...items);
        if (!items.length) ol.append(el('li', { class: 'empty' }, '(empty)'));
        return ol;
      };
      state.append(el('p', { class: 'explorer-label' }, `${t.container} (next first):`),
        list('explorer-frontier', frontier.map((f) => el('li', { 'data-node': name(f.node),
          'data-value': String(f.value) }, `${name(f.node)}(${value(f.value)})`))),
        el('p', { class: 'explorer-label' }, 'closed (with parent):'),
        list('explorer-closed', closed.map(([n, p]) => el('li', { 'data-node': name(n) },
          `${name(n)}(${p === null ? '-' : name(p)})`))),
        el('p', { class: 'explorer-label' }, 'terminal:'),
        list('explorer-terminal', terminal.map((n) => el('li', { 'data-node': name(n) }, name(n)))));
      if (done) {
        const r = t.result;
        state.append(el('p', { class: 'explorer-path' }, r.path
          ? `Path: ${r.path.map(name).join(' → ')} (${r.path.length - 1} edges, cost ${r.cost.toFixed(3)}); ` +
            `${r.expanded} expanded, ${r.generated} generated.`
          : `No path: the ${t.container} ran empty after ${r.expanded} expansions.`));
      }
      highlight(text, s ? [s.lines, ...(done ? [t.summary_lines] : [])] : []);
    };
    controls(root, t.steps.length, render)(0);
  }

  // ---- the grid mazes: several planners side by side, stepping together ----

  function mazeExplorer(script) {
    const m = JSON.parse(script.textContent);
    const [nx, ny] = m.dims, C = 24;
    const root = el('div', { class: 'explorer maze-explorer-ui', role: 'group',
      'aria-label': 'Step-through explorer: the planners on the maze, side by side' });
    script.after(root);
    const last = Math.max(...m.runs.map((r) => r.taken.length));
    const panels = el('div', { class: 'explorer-panels' });
    const xy = (i) => [(i % nx) * C, (ny - 1 - Math.floor(i / nx)) * C];
    const views = m.runs.map((run) => {
      const map = svg('svg', { class: 'explorer-maze', viewBox: `0 0 ${nx * C} ${ny * C}`, role: 'img',
        'aria-label': run.label });
      const cells = [];
      for (let i = 0; i < nx * ny; i++) {
        const [x, y] = xy(i);
        const wall = m.rows[ny - 1 - Math.floor(i / nx)][i % nx] === '#';
        const r = svg('rect', { x, y, width: C, height: C, class: wall ? 'cell wall' : 'cell' });
        map.append(r);
        cells.push(r);
      }
      const line = svg('polyline', { class: 'maze-path', points: '' });
      map.append(line);
      cells[m.start].classList.add('is-start');
      cells[m.goal].classList.add('is-goal');
      for (const [cell, mark] of [[m.start, 'S'], [m.goal, 'G']]) {
        const [x, y] = xy(cell);
        const t = svg('text', { x: x + C / 2, y: y + C * 0.7, class: 'mark' });
        t.textContent = mark;
        map.append(t);
      }
      const caption = el('p', { class: 'explorer-caption' });
      panels.append(el('figure', { class: 'explorer-panel', 'data-planner': run.planner },
        el('figcaption', {}, run.label), map, caption));
      return { run, cells, line, caption };
    });
    root.append(panels, el('p', { class: 'explorer-legend' },
      el('span', { class: 'key current' }), 'taken now ',
      el('span', { class: 'key frontier' }), 'in the open list ',
      el('span', { class: 'key closed' }), 'expanded ',
      el('span', { class: 'key path' }), 'path found (after the last step)'));

    const render = (k) => {
      for (const v of views) {
        const n = v.run.taken.length, j = Math.min(k, n);
        const closed = new Set(v.run.taken.slice(0, j).filter((c) => c !== m.goal));
        const frontier = new Set(j > 0 ? v.run.frontier[j - 1] : [m.start]);
        const now = j > 0 ? v.run.taken[j - 1] : null;
        v.cells.forEach((r, i) => {
          r.classList.toggle('is-current', i === now);
          r.classList.toggle('is-frontier', frontier.has(i));
          r.classList.toggle('is-closed', closed.has(i));
        });
        const done = j === n;
        v.line.setAttribute('points', done && v.run.path
          ? v.run.path.map((c) => xy(c).map((q) => q + C / 2).join(',')).join(' ') : '');
        const expanded = j > 0 ? v.run.expanded[j - 1] : 0;
        v.caption.dataset.step = String(j);
        v.caption.dataset.expanded = String(expanded);
        v.caption.textContent = `step ${j} of ${n}: ${expanded} expanded` +
          (done ? (v.run.path ? `, path of ${v.run.path.length - 1} moves` : ', no path') : '');
      }
    };
    controls(root, last, render)(0);
  }

  // ---- §5.2: the Cox–de Boor recursion trees, row by row, with the functions plotted ----

  function bsplineExplorer(script) {
    const cases = JSON.parse(script.textContent);
    let c = 0;
    const root = el('div', { class: 'explorer bspline-explorer-ui', role: 'group',
      'aria-label': 'Step-through explorer: the Cox–de Boor recursion' });
    script.after(root);
    const picker = el('div', { class: 'explorer-cases' });
    const rowsBox = el('ol', { class: 'bspline-rows' });
    const W = 420, H = 220, M = 24;
    const plot = svg('svg', { class: 'explorer-plot', viewBox: `0 0 ${W} ${H + 2 * M}`, role: 'img',
      'aria-label': 'the basis functions' });
    const caption = el('p', { class: 'explorer-caption bspline-caption' });
    root.append(picker, el('div', { class: 'explorer-body' }, rowsBox,
      el('div', { class: 'bspline-side' }, plot, caption)));
    let rowItems = [], curves = {}, support = null;

    const show = (i) => {
      c = i;
      const t = cases[c];
      picker.querySelectorAll('button').forEach((b, j) => b.classList.toggle('is-active', j === c));
      rowsBox.textContent = '';
      rowItems = t.rows.map((r) => el('li', { 'data-key': r.key }, r.text));
      rowsBox.append(...rowItems);
      plot.textContent = '';
      const [u0, u1] = [t.u[0], t.u[t.u.length - 1]];
      const X = (u) => M + (u - u0) / (u1 - u0) * (W - 2 * M), Y = (v) => M + (1 - v) * H;
      support = svg('rect', { class: 'support', x: 0, y: M, width: 0, height: H });
      plot.append(support, svg('line', { class: 'axis', x1: M, y1: Y(0), x2: W - M, y2: Y(0) }),
        svg('line', { class: 'axis', x1: M, y1: Y(1), x2: W - M, y2: Y(1) }));
      for (const knot of new Set(t.knots)) {
        const label = svg('text', { class: 'knot', x: X(knot), y: Y(0) + 14 });
        label.textContent = `u=${knot}`;
        plot.append(svg('line', { class: 'tick', x1: X(knot), y1: Y(0), x2: X(knot), y2: Y(0) + 4 }), label);
      }
      curves = {};
      for (const [key, values] of Object.entries(t.functions)) {
        const top = t.rows.some((r) => r.key === key && r.depth === 0);
        const line = svg('polyline', { class: top ? 'curve top' : 'curve', 'data-key': key,
          points: values.map((v, j) => `${X(t.u[j]).toFixed(1)},${Y(v).toFixed(1)}`).join(' ') });
        curves[key] = line;
        plot.append(line);
      }
      show.X = X;
    };
    cases.forEach((t, i) => {
      const b = el('button', { type: 'button', 'data-case': String(i) }, t.label);
      b.addEventListener('click', () => { go.stop(); show(i); go(0); });
      picker.append(b);
    });

    const render = (k) => {
      const t = cases[c], r = k > 0 ? t.rows[k - 1] : null;
      rowItems.forEach((li, i) => {
        li.hidden = i >= k;
        li.classList.toggle('is-current', i === k - 1);
      });
      Object.entries(curves).forEach(([key, line]) => line.classList.toggle('is-current', !!r && r.key === key));
      // Keep the current row in view inside the list (position: relative), not by scrolling the page.
      if (k > 0) rowsBox.scrollTop = Math.max(0, rowItems[k - 1].offsetTop - rowsBox.clientHeight / 2);
      if (r) {
        const [a, b] = r.support;
        support.setAttribute('x', show.X(a));
        support.setAttribute('width', Math.max(0, show.X(b) - show.X(a)));
        caption.textContent = r.caption;
        caption.dataset.key = r.key;
      } else {
        support.setAttribute('width', 0);
        caption.textContent = `${t.rows.filter((x) => x.depth === 0).length} basis functions; ` +
          'Next expands their trees row by row.';
        caption.dataset.key = '';
      }
    };
    show(0);
    const go = controls(root, () => cases[c].rows.length, render);
    go(0);
  }

  function start() {
    // Prose about the explorers (class explorer-only) is shown only when they run.
    document.documentElement.classList.add('explorers-on');
    document.querySelectorAll('script.search-explorer').forEach(graphExplorer);
    document.querySelectorAll('script.maze-explorer').forEach(mazeExplorer);
    document.querySelectorAll('script.bspline-explorer').forEach(bsplineExplorer);
  }
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();
