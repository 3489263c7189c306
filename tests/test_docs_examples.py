"""Every code block of README.md and docs/ runs, and its shown output is compared where deterministic.

The collector (``tests/docs_examples.py``) reads the fenced blocks of each page in order; a page runs
in its own temporary folder that holds links to the repository's ``configs/``, ``scenarios/``,
``tools/`` and ``benchmarks/``, so the commands run as written and their outputs stay out of the
checkout. What each kind of block does is described in that module; the directives (HTML comments
right before a fence) are ``file: NAME``, ``png: COMMITTED from PRODUCED``, ``slow`` and
``skip: REASON`` (only for the reasons in ``SKIP_REASONS``).
"""

from __future__ import annotations

import docs_examples as dx
import pytest

PAGES = dx.pages()


def test_every_page_is_collected_and_has_only_known_block_kinds():
    names = {p.relative_to(dx.ROOT).as_posix() for p in PAGES}
    assert {"README.md", "docs/tutorial.md", "docs/getting-started.md", "docs/commands/critical.md"} <= names
    for page in PAGES:
        for block in dx.blocks(page):  # raises on an unknown language, directive or skip reason
            assert block.lang in dx.RUNNERS, f"{page}: line {block.line}: {block.lang}"


def test_the_collector_runs_a_lot():
    counts = dx.count_examples(PAGES)
    # not a number to keep up: a floor that fails when the collector silently stops finding blocks
    assert counts["run"] >= 50 and counts["commands"] >= 45, counts
    assert counts["skip"] <= 8, counts


@pytest.mark.parametrize("page", [p for p in PAGES if dx.has_fast_blocks(p)], ids=dx.page_id)
def test_page_examples(page, tmp_path):
    dx.run_page(page, tmp_path, include_slow=False)


@pytest.mark.slow
@pytest.mark.parametrize("page", [p for p in PAGES if dx.has_slow_blocks(p)], ids=dx.page_id)
def test_page_examples_with_the_slow_ones(page, tmp_path):
    dx.run_page(page, tmp_path, include_slow=True)


def test_output_matching_with_ellipsis():
    assert dx.output_matches("a\nb 4 s\nc\n", "a\nb ... s\nc\n")
    assert dx.output_matches("a\nx\ny\nc\n", "a\n...\nc\n")
    assert dx.output_matches("a\nc\n", "a\n...\nc\n")
    assert dx.output_matches("a\n  x\nc\n", "a\n  ...\nc\n")
    assert not dx.output_matches("a\nb\n", "a\nc\n")
    assert not dx.output_matches("a\nb 4 s\n", "a\nb ... m\n")
    assert not dx.output_matches("a\n", "a\nb\n")


def test_console_blocks_are_split_into_commands_and_outputs():
    text = "$ echo 1\n1\n$ true \\\n  && echo 2\n2\n"
    assert dx.console_steps(text) == [("echo 1", "1\n"), ("true && echo 2", "2\n")]


def test_a_wrong_shown_output_fails(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("```console\n$ echo hello\nhullo\n```\n", encoding="utf-8")
    with pytest.raises(AssertionError, match="hullo"):
        dx.run_page(page, tmp_path / "work", include_slow=False)


def test_a_yaml_fragment_that_does_not_validate_fails(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("```yaml\nrequirements: {spin_deg_s: [3, 0.5], altitude_km: [200, 400]}\n```\n", encoding="utf-8")
    with pytest.raises(AssertionError, match="spin_deg_s"):
        dx.run_page(page, tmp_path / "work", include_slow=False)


def _inline_commands():
    """``cubesat-res ...`` in inline code spans of the pages (the prose's own examples)."""
    import re

    out = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        text = re.sub(r"```.*?```", "", text, flags=re.S)  # fenced blocks run in test_page_examples
        out += [(page, m) for m in re.findall(r"`(cubesat-res [^`]+)`", text)]
    return out


def test_inline_commands_name_real_commands_and_options():
    # the commands in the prose are not run (many need minutes), but their command and flags must exist
    import shlex

    import typer

    import cubesat_res.cli  # noqa: F401 - registers the commands
    from cubesat_res.cli.core import app

    group = typer.main.get_command(app)
    ctx = typer.Context(group, info_name="cubesat-res")
    found = _inline_commands()
    assert len(found) >= 20, len(found)
    bad = []
    for page, cmd in found:
        words = shlex.split(cmd.replace("…", "").replace("<", "").replace(">", ""))[1:]
        if not words or words[0].startswith("-") or words[0].isupper():  # `cubesat-res --help`, COMMAND
            continue
        sub = group.get_command(ctx, words[0])
        if sub is None:
            bad.append(f"{page.name}: {cmd}: no command {words[0]!r}")
            continue
        flags = {o for p in sub.params for o in getattr(p, "opts", []) + getattr(p, "secondary_opts", [])}
        flags |= {"--help", "-h"}
        bad += [
            f"{page.name}: {cmd}: no option {w}"
            for w in words[1:]
            if w.startswith("-") and w.split("=")[0] not in flags
        ]
    assert not bad, "\n".join(bad)
