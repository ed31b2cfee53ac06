"""check_examples.py catches an example no page shows how to run, and a run of one that is gone."""

import pathlib

from check_examples import problems


def book(tmp_path: pathlib.Path, pages: dict[str, str], examples: list[str]):
    (tmp_path / "examples").mkdir()
    (tmp_path / "src").mkdir()
    for name in examples:
        (tmp_path / "examples" / f"{name}.rs").write_text("fn main() {}\n")
    for name, text in pages.items():
        (tmp_path / "src" / name).write_text(text)
    return tmp_path / "examples", tmp_path / "src"


def test_a_run_line_or_a_source_include_shows_an_example(tmp_path):
    pages = {
        "a.md": "Run it: `cargo run --example dfs_trace`\n",
        "b.md": "```console\ncargo run --release --example hover_linear -- --data x.toml\n```\n",
        "c.md": "```console\ncargo run --example crazyflie --features crazyflie -- --dry-run\n```\n",
        "d.md": "```rust\n{{#include ../../examples/quintic.rs:main}}\n```\n",
    }
    assert problems(*book(tmp_path, pages, ["dfs_trace", "hover_linear", "crazyflie", "quintic"])) == []


def test_a_name_in_a_figure_or_a_snapshot_is_not_enough(tmp_path):
    pages = {"a.md": "![x](../figures/bfs_trace.svg)\n\n```text\n{{#include ../../snapshots/bfs_trace.snap:4:}}\n```\n"}
    found = problems(*book(tmp_path, pages, ["bfs_trace"]))
    assert found == ["examples/bfs_trace.rs is not shown in any chapter: no `cargo run --example bfs_trace` line and no include of its source"]


def test_a_run_of_a_missing_example_is_caught(tmp_path):
    found = problems(*book(tmp_path, {"a.md": "`cargo run --example dfs_trace`, then `cargo run --example gone`\n"}, ["dfs_trace"]))
    assert found == ["the book tells readers to run --example gone, which does not exist (examples/gone.rs)"]
