"""Every link of the built book resolves: to a file inside the book, and to an anchor on it.

Reads the HTML mdBook wrote (what a reader clicks, after includes and the `.md` -> `.html`
rewrite), so a link a page shows can only point at something the book contains:

- every `href` and `src` without a scheme (`a`, `link`, `img`, `script`, `source`, ...) names a
  file that exists inside the book folder (a folder counts if it holds `index.html`); a link that
  climbs out of the book, or to a chapter that was not built, is broken;
- every `#anchor` names an `id` (or an `<a name>`) on the page it points to, the same page for
  `#anchor` alone.

Links with a scheme (https:, mailto:, data:, javascript:) are not followed: the book is read
offline, and the browser check fails on any request that leaves the machine. 404.html is
checked against the `<base href>` it declares (the server root, where it is served).

Usage: python check_links.py BOOK_HTML_DIR ; exits 1 and lists every broken link.
"""

import html.parser
import pathlib
import posixpath
import re
import sys
import urllib.parse

SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.\-]*:")
LINK_ATTRS = {"href", "src"}


class Page(html.parser.HTMLParser):
    """The ids a page defines and the links it makes (with their line numbers)."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[tuple[int, str, str]] = []  # (line, tag, url)
        self.base: str | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        if tag == "base" and a.get("href") is not None:
            self.base = a["href"]
        for name, value in attrs:
            if name in LINK_ATTRS and value is not None and tag != "base":
                self.links.append((self.getpos()[0], tag, value))

    handle_startendtag = handle_starttag


def parse(path: pathlib.Path) -> Page:
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    page.close()
    return page


def check(root: pathlib.Path, counts: dict | None = None) -> list[str]:
    """Every broken link under `root`, as 'page:line: message'; `counts` gets what was checked."""
    counts = {} if counts is None else counts
    counts.update(links=0, anchors=0)
    root = root.resolve()
    pages = {p.relative_to(root).as_posix(): parse(p) for p in sorted(root.rglob("*.html"))}
    problems = []
    for rel, page in pages.items():
        here = posixpath.dirname(rel)
        if page.base is not None:
            if page.base.startswith("/") and not page.base.startswith("//"):
                here = page.base.strip("/")
            else:
                problems.append(f"{rel}: <base href={page.base!r}> is not a path in the book")
                continue
        for line, tag, url in page.links:
            where = f"{rel}:{line}: <{tag}> {url!r}"
            if SCHEME.match(url) or url.startswith("//"):
                continue  # not a file of the book (the browser check forbids fetching it)
            counts["links"] += 1
            target, _, fragment = url.partition("#")
            target = target.split("?", 1)[0]
            path = urllib.parse.unquote(target)
            if path == "":
                resolved = rel
            else:
                joined = path.lstrip("/") if path.startswith("/") else posixpath.join(here, path)
                resolved = posixpath.normpath(joined)
                if resolved == ".." or resolved.startswith("../") or resolved.startswith("/"):
                    problems.append(f"{where}: points outside the book")
                    continue
                file = root / resolved
                if file.is_dir():
                    resolved = posixpath.join(resolved, "index.html") if resolved != "." else "index.html"
                    file = root / resolved
                if not file.is_file():
                    problems.append(f"{where}: no such file in the book ({resolved})")
                    continue
            if fragment:
                counts["anchors"] += 1
                anchor = urllib.parse.unquote(fragment)
                target_page = pages.get(resolved)
                if target_page is None:
                    problems.append(f"{where}: #{anchor} on a file that is not a page ({resolved})")
                elif anchor not in target_page.ids:
                    problems.append(f"{where}: no anchor #{anchor} on {resolved}")
    return problems


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1])
    if not (root / "index.html").is_file():
        print(f"{root}: no index.html (was the book built?)", file=sys.stderr)
        return 2
    counts: dict = {}
    problems = check(root, counts)
    for p in problems:
        print(f"broken link: {p}")
    pages = sum(1 for _ in root.rglob("*.html"))
    print(f"links: {pages} pages, {counts['links']} links to files of the book "
          f"({counts['anchors']} with an #anchor), {len(problems)} broken")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
