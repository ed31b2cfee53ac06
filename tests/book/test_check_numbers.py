"""The number check must catch a hand-typed answer and accept a pinned or declared one."""

from check_numbers import check_page


def page_with(tmp_path, prose: str):
    (tmp_path / "answer.snap").write_text("---\nsource: x\n---\nmax |v| = 1.875000 at t = 0.500000 s\n")
    page = tmp_path / "page.md"
    page.write_text("# Page\n\n```text\n{{#include answer.snap:4:}}\n```\n\n" + prose + "\n")
    return check_page(page, tmp_path)


def test_hand_typed_number_is_caught(tmp_path):
    problems = page_with(tmp_path, "The peak speed is 2.5 m/s.")
    assert len(problems) == 1 and "2.5 is stated by hand" in problems[0]


def test_pinned_number_and_its_rounding_pass(tmp_path):
    assert page_with(tmp_path, "The peak speed is 1.875 m/s, or 1.88 rounded, at 0.5 s.") == []


def test_declared_quote_and_section_references_pass(tmp_path):
    prose = "<!-- report numbers: 24.6 -->\nThe report (§4.4, Part 4.6) wrote 24.6."
    assert page_with(tmp_path, prose) == []
