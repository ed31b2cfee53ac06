"""The link check of the built book fails on each kind of broken link, and passes a sound book."""

import pathlib

import check_links


def book(tmp_path: pathlib.Path, pages: dict[str, str]) -> pathlib.Path:
    for name, body in pages.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(f"<!DOCTYPE html><html><body>{body}</body></html>", encoding="utf-8")
    return tmp_path


SOUND = {
    "index.html": '<h1 id="top">T</h1><a href="ch/a.html">a</a> <a href="#top">top</a> <a href="ch/">dir</a>',
    "ch/index.html": '<a href="../index.html#top">home</a>',
    "ch/a.html": '<h2 id="x-y">x</h2><a href="#x-y">self</a> <a href="a.html#x-y">same</a> '
    '<img src="../fig.svg"> <a href="https://example.org/#nope">web</a> <a href="mailto:a@b">m</a> '
    '<a name="old"></a><a href="#old">named</a> <a href="../index.html?q=1#top">query</a>',
}


def test_a_sound_book_passes(tmp_path):
    root = book(tmp_path, SOUND)
    (root / "fig.svg").write_text("<svg/>")
    assert check_links.check(root) == []
    assert check_links.main(["check_links.py", str(root)]) == 0


def test_a_link_to_a_missing_page_fails(tmp_path):
    root = book(tmp_path, {**SOUND, "index.html": SOUND["index.html"] + '<a href="ch/b.html">b</a>'})
    (root / "fig.svg").write_text("<svg/>")
    problems = check_links.check(root)
    assert len(problems) == 1 and "no such file in the book (ch/b.html)" in problems[0]
    assert check_links.main(["check_links.py", str(root)]) == 1


def test_a_missing_anchor_fails_on_another_page_and_on_the_same_page(tmp_path):
    pages = {**SOUND, "index.html": SOUND["index.html"] + '<a href="ch/a.html#x_y">typo</a><a href="#nowhere">n</a>'}
    root = book(tmp_path, pages)
    (root / "fig.svg").write_text("<svg/>")
    problems = check_links.check(root)
    assert len(problems) == 2
    assert "no anchor #x_y on ch/a.html" in problems[0]
    assert "no anchor #nowhere on index.html" in problems[1]


def test_a_missing_image_and_a_link_out_of_the_book_fail(tmp_path):
    pages = {**SOUND, "index.html": SOUND["index.html"] + '<a href="../outside.html">out</a>'}
    root = book(tmp_path, pages)  # fig.svg not written
    problems = check_links.check(root)
    assert any("points outside the book" in p for p in problems)
    assert any("<img> '../fig.svg': no such file" in p for p in problems)
    assert len(problems) == 2


def test_an_anchor_on_a_file_that_is_not_a_page_fails(tmp_path):
    root = book(tmp_path, {**SOUND, "index.html": SOUND["index.html"] + '<a href="fig.svg#a">x</a>'})
    (root / "fig.svg").write_text("<svg/>")
    problems = check_links.check(root)
    assert len(problems) == 1 and "not a page" in problems[0]


def test_a_404_page_resolves_from_its_base(tmp_path):
    root = book(tmp_path, {**SOUND, "404.html": '<base href="/"><a href="ch/a.html#x-y">a</a><a href="ch/zz.html">z</a>'})
    (root / "fig.svg").write_text("<svg/>")
    problems = check_links.check(root)
    assert len(problems) == 1 and "404.html" in problems[0] and "ch/zz.html" in problems[0]
