// The browser check of the folded hints and answers (issue 24), called by check.mjs for every
// page, on the page it has already loaded. Each <details> must be closed at load (its content not
// shown); a click on its <summary> must open it onto content that is shown, not empty and
// rendered (no formula failed, no raw TeX or `{{#` preprocessor text left in its text, no error
// thrown or logged by the click); a second click must close it again, and it must stay closed
// once the page's toggle handlers have run. A nested <details> is checked the same way while the
// one around it is open.
//
// All of a page's clicks run in one call into the page, in one task: the summaries' click()
// (a click's activation, not a mouse at a point: nothing checks the summary is not covered), and
// each state read right after it (reading a layout updates it). Only then does the page get a turn,
// for the `toggle` events the clicks queued, which are awaited together. Letting the page render
// between clicks took 13 s on print.html (39 details, each toggle a new layout and paint of the
// whole book), and scrolling each summary into view 28 s; in one task it takes about 1 s. So a
// page whose toggle handler fills a details' content on opening would be read before it is
// filled: the book has no such handler. Every <details> is left closed and the page is not
// scrolled, so the screenshot taken after shows the page as loaded.
//
// Returns how many <details> the page has; each problem goes to `complain`, naming the summary.
export async function checkDetails(page, rawTex, complain) {
  const { count, problems } = await page.evaluate(async (rawTexSource) => {
    const all = [...document.querySelectorAll('details')];
    const problems = [];
    if (!all.length) return { count: 0, problems };
    // The page's raw-TeX test, and MathJax's \( and \[ too (the book's preprocessor reads only $).
    const rawTex = new RegExp(`${rawTexSource}|\\\\\\(|\\\\\\[`);
    const summaryOf = (d) => d.querySelector(':scope > summary');
    const name = (d) => {
      const s = summaryOf(d);
      const text = s ? s.textContent.trim().replace(/\s+/g, ' ') : '(no <summary>)';
      return `folded "${text}" (details ${all.indexOf(d) + 1} of ${all.length})`;
    };
    // What the details folds: every child but its summary (blank text and comments aside).
    const content = (d) => [...d.childNodes].filter((n) => n !== summaryOf(d) &&
      (n.nodeType === Node.ELEMENT_NODE || (n.nodeType === Node.TEXT_NODE && n.textContent.trim() !== '')));
    const elements = (d) => content(d).filter((n) => n.nodeType === Node.ELEMENT_NODE);
    // An element is shown if it is rendered with an area. Chromium lays out the text of a closed
    // details all the same, so text straight in it is shown if the details' rendered text
    // (innerText, which leaves out what is folded) holds more than its summary's.
    const shown = (n) => n.checkVisibility() && [...n.getClientRects()].some((r) => r.width > 0 && r.height > 0);
    const anyShown = (d) => content(d).some((n) => (n.nodeType === Node.ELEMENT_NODE ? shown(n)
      : d.innerText.trim().length > summaryOf(d).innerText.trim().length));
    // Something to read or look at: text, or a picture.
    const MEDIA = 'img, svg, canvas, video';
    const readable = (d) => content(d).some((n) => (n.nodeType === Node.TEXT_NODE ? n.textContent : n.innerText).trim() !== '' ||
      (n.nodeType === Node.ELEMENT_NODE && (n.matches(MEDIA) || n.querySelector(MEDIA) !== null)));
    // The text a reader reads in it, code and rendered formulas aside: code may show `{{#` and
    // `$` on purpose, and a formula KaTeX failed on is counted by its .katex-error.
    // (A walk of its own, not a TreeWalker: a TreeWalker's filter is a callback, which throws
    // "no longer runnable" while the page is paused, as print.html is while it prints.)
    const SKIP = 'pre, code, kbd, samp, script, style, .katex';
    const textOf = (n) => (n.nodeType === Node.TEXT_NODE ? n.textContent
      : n.nodeType === Node.ELEMENT_NODE && !n.matches(SKIP) ? [...n.childNodes].map(textOf).join('') : '');
    const prose = (d) => content(d).map(textOf).join('\n');

    // Errors thrown or logged while a click or a toggle handler runs, put to its details. A
    // capturing listener on window runs before the page's own on the details, and a listener
    // added to each details now runs after them.
    let current = null;
    const onError = (e) => { if (current) problems.push(`${current} threw: ${e.message}`); };
    const onRejection = (e) => { if (current) problems.push(`${current} left a rejected promise: ${e.reason}`); };
    const consoleError = console.error;
    console.error = (...args) => {
      if (current) problems.push(`${current} logged a console error: ${args.join(' ')}`);
      return consoleError.apply(console, args);
    };
    const beforeToggle = (e) => { if (all.includes(e.target)) current = `${name(e.target)}: a toggle handler`; };
    const pending = new Set();
    let settled = () => {};
    const afterToggle = (e) => {
      current = null;
      pending.delete(e.currentTarget);
      if (!pending.size) settled();
    };
    window.addEventListener('error', onError);
    window.addEventListener('unhandledrejection', onRejection);
    window.addEventListener('toggle', beforeToggle, true);
    for (const d of all) d.addEventListener('toggle', afterToggle);
    // A click on the summary; whether it changed the details' state.
    const click = (d, which) => {
      const was = d.open;
      current = `${name(d)}: the ${which} click`;
      summaryOf(d).click();
      current = null;
      if (d.open !== was) pending.add(d);
      return d.open !== was;
    };

    const clicked = [];
    const check = (d) => {
      const what = name(d);
      if (!summaryOf(d)) { problems.push(`${what}: no <summary> to click`); return; }
      if (d.open) { problems.push(`${what}: open when the page loads`); return; }
      if (anyShown(d)) { problems.push(`${what}: its content shows before it is opened`); return; }
      if (!click(d, 'first')) { problems.push(`${what}: a click on its summary did not open it`); return; }
      if (!readable(d)) problems.push(`${what}: opened, its content is empty`);
      else if (!anyShown(d)) problems.push(`${what}: opened, its content is not shown`);
      const failed = elements(d).reduce((k, n) => k + n.querySelectorAll('.katex-error').length + (n.matches('.katex-error') ? 1 : 0), 0);
      if (failed) problems.push(`${what}: opened, ${failed} formulas failed to render`);
      const text = prose(d);
      const tex = text.match(rawTex);
      if (tex) problems.push(`${what}: opened, raw TeX left in its text: "${tex[0].slice(0, 40)}"`);
      const pre = text.match(/\{\{#[^}\n]{0,40}/);
      if (pre) problems.push(`${what}: opened, preprocessor text left in its text: "${pre[0]}"`);
      // The details folded inside this one, while it is open.
      for (const inner of elements(d).flatMap((n) => [n, ...n.querySelectorAll('details')])
        .filter((e) => e.matches('details') && e.parentElement.closest('details') === d)) check(inner);
      if (!click(d, 'second')) { problems.push(`${what}: a second click on its summary did not close it`); return; }
      if (anyShown(d)) { problems.push(`${what}: closed again, its content still shows`); return; }
      clicked.push(d);
    };

    try {
      for (const d of all.filter((e) => !e.parentElement.closest('details'))) check(d);
      // The toggle events the clicks queued (one or two a details), and what their handlers do.
      if (pending.size) {
        await new Promise((resolve) => {
          const timer = setTimeout(resolve, 2000);
          settled = () => { clearTimeout(timer); resolve(); };
        });
      }
      for (const d of clicked) if (d.open || anyShown(d)) problems.push(`${name(d)}: closed again, it opened once its toggle handlers ran`);
    } finally {
      window.removeEventListener('error', onError);
      window.removeEventListener('unhandledrejection', onRejection);
      window.removeEventListener('toggle', beforeToggle, true);
      for (const d of all) d.removeEventListener('toggle', afterToggle);
      console.error = consoleError;
      // Whatever a failure left open is closed, so the screenshot shows the page as loaded.
      for (const d of all) d.open = false;
    }
    return { count: all.length, problems };
  }, rawTex.source);
  for (const p of problems) complain(p);
  return count;
}
