"""Numbers, tables and links in README.md, CHANGELOG.md and docs/ cannot drift from the code.

Every number recomputed here is compared at the precision it is printed with (half a unit in
its last printed digit), so a change in the model that moves a printed digit fails the test.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
README = ROOT / "README.md"

sys.path.insert(0, str(ROOT / "tools"))
import validation_report as vr  # noqa: E402


def _half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of a number like '0.671', '1.648e-9', '5.0e-6'."""
    mant, _, exp = printed.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 0.5 * 10.0 ** (-decimals) * (10.0 ** int(exp) if exp else 1.0)


def _num(cell: str) -> str:
    """The first number in a table cell, with the typographic minus normalised."""
    m = re.search(r"[-+−]?\d+(?:\.\d+)?(?:e[-+−]?\d+)?", cell.replace("\u2212", "-"), re.I)
    assert m, f"no number in {cell!r}"
    return m.group(0).replace("−", "-")


def _table_after(text: str, header_start: str) -> list[list[str]]:
    """Rows (cells) of the Markdown table whose header row starts with ``header_start``."""
    lines = text.splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith(header_start))
    rows = []
    for line in lines[i + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]])
    return rows


CRIT_HEADER = "| case | ratio | H [km] | published [°/s] | computed [°/s] | diff |"


@pytest.mark.parametrize("path", [DOCS / "validation.md", README], ids=["validation.md", "README.md"])
def test_critical_rate_table_matches_eq_29(path):
    rows = _table_after(path.read_text(encoding="utf-8"), CRIT_HEADER)
    computed = {(r[1], r[2], r[3]): r for r in vr.critical_table()}
    assert len(rows) == len(vr.PUBLISHED_CRITICAL)
    for case, ratio, h, published, comp, diff in rows:
        k_res, precession = ratio.replace("−", "-").split()
        key = (k_res, precession, float(h))
        assert key in computed, f"{path.name}: no such case {key}"
        _, _, _, _, pub, value, diff_pct = computed[key]
        assert float(_num(published)) == pytest.approx(pub)
        # printed precision: half a unit in the last digit (3 decimals, 0.1 %)
        assert abs(value - float(_num(comp))) <= _half_unit(_num(comp)) + 1e-12, f"{case}: {value:.4f} vs {comp}"
        assert abs(diff_pct - float(_num(diff))) <= _half_unit(_num(diff)) + 1e-9, f"{case}: {diff_pct:.2f} vs {diff}"


REORIENT_HEADER = "| method | T [s] | ∫u² dt [N²m²s] | max \\|u\\| [N·m] | feasible |"
REORIENT_KEYS = {
    "inverse": "inverse",
    "time-optimal (flown)": "time-optimal",
    "min-energy": "min-energy",
    "inverse at T* = 433.95 s": "inverse-at-time-optimal",
}


@pytest.fixture(scope="module")
def appendix_b():
    from cubesat_res.analysis.reorient.plan import run_all
    from cubesat_res.analysis.reorient.problem import problem_from_scenario
    from cubesat_res.config import load_scenario

    return run_all(problem_from_scenario(load_scenario(ROOT / "scenarios" / "reorient-appendix-b-all.yaml")))


@pytest.mark.parametrize(
    "path", [DOCS / "validation.md", DOCS / "commands" / "reorient.md"], ids=["validation.md", "commands/reorient.md"]
)
def test_appendix_b_reorientation_table_matches_a_run(path, appendix_b):
    # one run of all four programs (≈ 0.6 s, shared by both files through the module fixture)
    rows = _table_after(path.read_text(encoding="utf-8"), REORIENT_HEADER)
    assert [r[0] for r in rows] == list(REORIENT_KEYS)
    for method, t, energy, umax, feasible in rows:
        m = appendix_b[REORIENT_KEYS[method]]
        for printed, value in ((t, m.duration_s), (energy, m.energy_N2m2s), (umax, m.max_torque_Nm)):
            p = _num(printed)
            # tolerance = the printed precision (half a unit in the last digit)
            assert abs(value - float(p)) <= _half_unit(p) * (1 + 1e-9), f"{method}: {value:.6g} vs {printed}"
        assert (feasible == "yes") == m.feasible, method
    t_star = appendix_b["time-optimal"].details["analytic_duration_s"]
    assert float(re.search(r"T\* = ([\d.]+) s", rows[3][0]).group(1)) == pytest.approx(t_star, abs=0.005)


def _readme_block(command: str) -> str:
    text = README.read_text(encoding="utf-8")
    start = text.index(f"$ {command}\n") + len(f"$ {command}\n")
    return text[start : text.index("```", start)]


def test_readme_critical_example_is_the_cli_output():
    exe = Path(sys.executable).with_name("cubesat-res")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "cubesat_res.cli"]
    out = subprocess.run(
        cmd + ["critical", "--alt", "300:320"],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
        env={**__import__("os").environ, "PYTHONPATH": str(ROOT)},
    ).stdout
    assert _readme_block("cubesat-res critical --alt 300:320") == out


def _tracked_files() -> list[Path]:
    out = subprocess.run(["git", "ls-files"], capture_output=True, text=True, cwd=ROOT)
    if out.returncode != 0:
        pytest.skip("not a git checkout")
    return [ROOT / f for f in out.stdout.splitlines() if (ROOT / f).is_file()]


def test_no_file_refers_to_external_model_notes():
    needles = ("MODEL" + ".md", "../" + "shared")  # split so this file does not match itself
    offenders = []
    for f in _tracked_files():
        try:
            text = f.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        offenders += [f"{f.relative_to(ROOT)}: {n}" for n in needles if n in text]
    assert not offenders, "\n".join(offenders)


LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def _markdown_files() -> list[Path]:
    return sorted(DOCS.rglob("*.md")) + [README, ROOT / "CHANGELOG.md"]


def _anchors(path: Path) -> set[str]:
    """Anchors of the headings of a Markdown file: GitHub's slugs and MkDocs' (Python-Markdown toc)."""
    out = set()
    in_fence = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if re.match(r"\s*```", line):
            in_fence = not in_fence
        m = None if in_fence else re.match(r"#{1,6}\s+(.*)", line)
        if m:
            title = m.group(1).strip().lower()
            out.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))  # GitHub
            out.add(re.sub(r"[-\s]+", "-", re.sub(r"[^\w\s-]", "", title)).strip("-"))  # MkDocs
    return out


@pytest.mark.parametrize("path", _markdown_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_point_to_existing_files_and_headings(path):
    bad = []
    for target in LINK.findall(path.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:", target):  # http:, https:, mailto:
            continue
        file_part, _, anchor = target.partition("#")
        dest = (path.parent / file_part).resolve() if file_part else path
        if not dest.exists():
            bad.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(f"{target}: no heading with that anchor")
    assert not bad, f"{path.name}: " + "; ".join(bad)


def test_the_anchor_helper_knows_both_slug_styles(tmp_path):
    page = tmp_path / "p.md"
    page.write_text("# `check --method atlas`\n```\n# not a heading\n```\n## Runs in Foxglove\n", encoding="utf-8")
    assert _anchors(page) == {"check---method-atlas", "check-method-atlas", "runs-in-foxglove"}


# --- the README is a front page -------------------------------------------------------------------


def _fences(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if re.match(r"\s*```", line)]


@pytest.mark.parametrize("path", _markdown_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_code_fences_are_balanced(path):
    # an odd fence swaps code and prose for the rest of the page on every renderer
    fences = _fences(path.read_text(encoding="utf-8"))
    assert len(fences) % 2 == 0, f"{len(fences)} fences"
    assert all(f == "```" for f in fences[1::2]), "a closing fence carries a language: a fence is missing"


def test_readme_is_a_front_page():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 200
    # the two set-up commands, as shell lines CI and newcomers copy
    assert re.search(r'^pip install -e "\.\[dev,validation\]"$', text, re.M)
    assert re.search(r"^python -m pytest$", text, re.M)
    # .ci/run takes the first line starting `pip install -e ` as its set-up command: it must be the
    # one with the test extras (the install lines above it are spelled `python -m pip install`)
    first = re.search(r"^pip install -e .*$", text, re.M).group(0)
    assert re.sub(r"\s+#.*$", "", first) == 'pip install -e ".[dev,validation]"', first


def test_readme_command_table_lists_every_command():
    import typer

    import cubesat_res.cli  # noqa: F401 - registers the commands
    from cubesat_res.cli.core import app

    group = typer.main.get_command(app)
    aliases = {"critical-speeds", "mc"}
    rows = _table_after(README.read_text(encoding="utf-8"), "| command | what it does | exit codes |")
    listed = [re.match(r"`([\w-]+)", r[0]).group(1) for r in rows]
    assert sorted(listed) == sorted(set(group.commands) - aliases)
    for alias, target in (("critical-speeds", "critical"), ("mc", "montecarlo")):
        assert f"alias `{alias}`" in next(r[0] for r in rows if r[0].startswith(f"`{target}"))


def test_readme_exit_code_table_covers_the_domain_errors():
    from cubesat_res import errors

    rows = _table_after(README.read_text(encoding="utf-8"), "| exit code | meaning |")
    documented = {int(r[0]) for r in rows}
    raised = {cls.exit_code for cls in vars(errors).values() if isinstance(cls, type) and hasattr(cls, "exit_code")}
    assert raised | {0, 130, 143} <= documented, raised - documented
    assert "CUBESAT_RES_DEBUG=1" in next(r[1] for r in rows if r[0] == "70")


def _declared_extras() -> set[str]:
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    section = text.split("[project.optional-dependencies]", 1)[1].split("\n[", 1)[0]
    return set(re.findall(r"^(\w[\w-]*)\s*=", section, re.M))


def test_every_extra_named_in_a_pip_line_is_declared():
    # the pip lines are the blocks the docs test skips ("installs packages"): checked here instead
    named = set()
    for path in _markdown_files():
        for extras in re.findall(r'pip install -e "\.\[([\w,-]+)\]"', path.read_text(encoding="utf-8")):
            named.update(extras.split(","))
    assert {"dev", "validation", "distributed", "docs"} <= named
    assert named <= _declared_extras(), named - _declared_extras()


def test_every_benchmark_script_named_exists():
    text = (DOCS / "benchmarks.md").read_text(encoding="utf-8")
    named = set(re.findall(r"python (benchmarks/\w+\.py)", text))
    assert len(named) >= 5 and all((ROOT / n).is_file() for n in named), named
    assert {f"benchmarks/{p.name}" for p in (ROOT / "benchmarks").glob("bench_*.py")} <= named


@pytest.mark.slow
def test_the_dask_cluster_recipe_runs(tmp_path):
    """docs/dask.md's scheduler / worker / --scheduler recipe, on one machine (HEAD = 127.0.0.1)."""
    import os
    import shutil
    import socket
    import time

    pytest.importorskip("distributed")
    text = (DOCS / "dask.md").read_text(encoding="utf-8")
    block = text[text.index("dask scheduler ") :]
    block = block[: block.index("```")]
    lines = [line.split("#")[0].strip() for line in block.splitlines() if line.strip()]
    assert [line.split()[:2] for line in lines] == [
        ["dask", "scheduler"],
        ["dask", "worker"],
        ["cubesat-res", "montecarlo"],
    ]
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    bindir = Path(sys.executable).parent
    env = {**os.environ, "PATH": f"{bindir}{os.pathsep}{os.environ['PATH']}"}
    sub = lambda line: line.replace("tcp://HEAD:8786", address)  # noqa: E731
    scheduler = subprocess.Popen(
        lines[0].split() + ["--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
        env=env,
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    worker = None
    try:
        worker = subprocess.Popen(
            sub(lines[1]).split() + ["--no-dashboard"],
            env=env,
            cwd=tmp_path,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for name in ("scenarios", "configs"):
            (tmp_path / name).symlink_to(ROOT / name)
        cmd = sub(lines[2]).split() + ["--samples", "4", "--quiet", "--no-plots"]
        deadline = time.time() + 60
        while True:  # the worker needs a moment to register
            out = subprocess.run(cmd, env=env, cwd=tmp_path, capture_output=True, text=True, timeout=600)
            if out.returncode == 0 or time.time() > deadline:
                break
            time.sleep(2)
        assert out.returncode == 0, out.stderr
        import json

        summary = json.loads((tmp_path / "runs" / "mc" / "summary.json").read_text(encoding="utf-8"))
        assert summary["executor"] == "dask" and summary["counts"]["samples"] == 4
    finally:
        for proc in (worker, scheduler):
            if proc is not None:
                proc.terminate()
                proc.wait(timeout=30)
        shutil.rmtree(tmp_path / "runs", ignore_errors=True)
