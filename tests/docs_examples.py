"""The collector of ``tests/test_docs_examples.py``: the fenced code blocks of README.md and docs/.

A page's blocks run in order in one work folder (links to ``configs/``, ``scenarios/``, ``tools/``,
``benchmarks/`` of the checkout), so a page can write a file and use it in the next block.

Kinds of block (the fence's language):

- ``console``: ``$ COMMAND`` lines (a trailing ``\\`` continues a command), each followed by the
  stdout it prints. Every command runs in bash and must exit 0 (``; echo $?`` shows a verdict's exit
  code as output); when output is shown it must match: a line ``...`` stands for any number of
  lines, ``...`` inside a line for any text (timings, wall times).
- ``bash``: every line that is not a comment runs in bash and must exit 0; the output is not shown.
  With ``<!-- file: NAME -->`` the block is a script: written to NAME and checked by ``bash -n``.
- ``yaml``: with ``<!-- file: NAME -->`` before it, written to NAME (a scenario or config the next
  commands use) and loaded with :func:`cubesat_res.config.load_scenario`; otherwise a fragment,
  deep-merged onto a small complete scenario and loaded the same way, so every field it shows
  must exist and validate.
- ``json``: parsed.
- ``python``: executed, one namespace per page.

Directives, HTML comments on the line(s) right before a fence: ``file: NAME``;
``png: COMMITTED from PRODUCED`` (after the block ran, PRODUCED exists and has the pixel size of the
committed chart COMMITTED, a path relative to the page); ``slow`` (runs only in the slow test);
``ci-steps`` (a CI file in YAML: its ``run``/``script`` steps run in bash, less the ``pip install`` lines);
``skip: REASON`` with a reason from :data:`SKIP_REASONS` (blocks that cannot run inside the test
suite; each has its own test or is not an example: see the reasons).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINKED = ("configs", "scenarios", "tools", "benchmarks")

#: Why a block may be left out, and where it is checked instead.
SKIP_REASONS = {
    "installs packages": "pip lines: tests/test_docs.py checks that every extra they name is declared",
    "runs the test suite": "python -m pytest inside the test suite would recurse; CI runs it",
    "needs a cluster": "the dask scheduler/worker recipe: tests/test_docs.py runs it on 127.0.0.1 (slow)",
    "builds the docs": "mkdocs build: .ci/docs runs it",
    "measures for minutes": "the benchmark scripts: their --help runs on the page, tests/test_docs.py checks they exist",
    "a diagram": "a text drawing, not an example (the only use of ``text`` blocks)",
}

INSTALL = re.compile(r"^\s*(python -m )?pip3? install ")
FENCE = re.compile(r"^(\s*)```([\w-]*)\s*$")
DIRECTIVE = re.compile(r"^\s*<!--\s*(file|png|slow|skip|ci-steps)\s*:?\s*(.*?)\s*-->\s*$")


@dataclass
class Block:
    page: Path
    line: int  # 1-based line of the opening fence
    lang: str
    text: str
    directives: dict = field(default_factory=dict)

    @property
    def slow(self) -> bool:
        return "slow" in self.directives

    @property
    def skipped(self) -> bool:
        return "skip" in self.directives

    def where(self) -> str:
        return f"{self.page.relative_to(ROOT) if self.page.is_relative_to(ROOT) else self.page}:{self.line}"


def pages() -> list[Path]:
    return [ROOT / "README.md"] + sorted((ROOT / "docs").rglob("*.md"))


def page_id(page: Path) -> str:
    return page.relative_to(ROOT).as_posix()


def blocks(page: Path) -> list[Block]:
    """The fenced blocks of a page with their directives; unknown languages or directives raise."""
    lines = page.read_text(encoding="utf-8").splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, lang = m.group(1), m.group(2)
        start = i
        body = []
        i += 1
        while i < len(lines) and not re.match(rf"^{indent}```\s*$", lines[i]):
            body.append(lines[i][len(indent) :] if lines[i].startswith(indent) else lines[i].lstrip())
            i += 1
        if i == len(lines):
            raise AssertionError(f"{page}:{start + 1}: unclosed code fence")
        i += 1
        directives = {}
        k = start - 1
        while k >= 0 and DIRECTIVE.match(lines[k]):
            d = DIRECTIVE.match(lines[k])
            directives[d.group(1)] = d.group(2)
            k -= 1
        block = Block(page, start + 1, lang, "\n".join(body) + "\n", directives)
        if lang not in RUNNERS:
            raise AssertionError(f"{block.where()}: code block of unknown kind {lang!r} (allowed: {sorted(RUNNERS)})")
        if lang == "text" and directives.get("skip") != "a diagram":
            raise AssertionError(f"{block.where()}: a text block must be a diagram (<!-- skip: a diagram -->)")
        if block.skipped and directives["skip"] not in SKIP_REASONS:
            raise AssertionError(f"{block.where()}: skip reason {directives['skip']!r} not in {sorted(SKIP_REASONS)}")
        out.append(block)
    return out


def has_fast_blocks(page: Path) -> bool:
    return any(not b.skipped and not b.slow for b in blocks(page))


def has_slow_blocks(page: Path) -> bool:
    return any(b.slow and not b.skipped for b in blocks(page))


def count_examples(paths) -> dict:
    counts = {"run": 0, "slow": 0, "skip": 0, "commands": 0}
    for page in paths:
        for b in blocks(page):
            if b.skipped:
                counts["skip"] += 1
                continue
            counts["run"] += 1
            counts["slow"] += b.slow
            if b.lang == "console":
                counts["commands"] += len(console_steps(b.text))
            elif b.lang == "bash":
                counts["commands"] += len(_bash_lines(b.text))
    return counts


# --- output comparison -------------------------------------------------------------------------


def _line_matches(actual: str, expected: str) -> bool:
    if "..." not in expected:
        return actual == expected
    pattern = ".*".join(re.escape(part) for part in expected.split("..."))
    return re.fullmatch(pattern, actual) is not None


def output_matches(actual: str, expected: str) -> bool:
    """``expected`` with ``...`` lines (any number of lines) and ``...`` in a line (any text)."""
    a = [line.rstrip() for line in actual.rstrip("\n").splitlines()]
    e = [line.rstrip() for line in expected.rstrip("\n").splitlines()]

    def match(i: int, j: int) -> bool:
        if j == len(e):
            return i == len(a)
        if e[j].strip() == "...":
            return any(match(k, j + 1) for k in range(i, len(a) + 1))
        return i < len(a) and _line_matches(a[i], e[j]) and match(i + 1, j + 1)

    return match(0, 0)


def console_steps(text: str) -> list[tuple[str, str]]:
    """(command, expected output) pairs of a console block."""
    steps: list[list] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("$ "):
            cmd = line[2:]
            while cmd.endswith("\\") and i + 1 < len(lines):
                i += 1
                cmd = cmd[:-1].rstrip() + " " + lines[i].strip()
            steps.append([cmd, ""])
        elif steps:
            steps[-1][1] += line + "\n"
        elif line.strip():
            raise AssertionError(f"console block: output before the first '$ ' command: {line!r}")
        i += 1
    return [(c, o) for c, o in steps]


def _bash_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")]


# --- running -----------------------------------------------------------------------------------


def _env() -> dict:
    bindir = str(Path(sys.executable).parent)
    env = {
        **os.environ,
        "PATH": bindir + os.pathsep + os.environ.get("PATH", ""),
        "MPLBACKEND": "Agg",
        "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
        "COLUMNS": "200",
    }
    env.pop("CUBESAT_RES_DEBUG", None)
    return env


def _sh(cmd: str, work: Path, where: str) -> str:
    proc = subprocess.run(
        ["bash", "-c", cmd], cwd=work, env=_env(), capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=900
    )
    assert proc.returncode == 0, f"{where}: `{cmd}` exited {proc.returncode}\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


def _run_console(block: Block, work: Path, ns: dict) -> None:
    steps = console_steps(block.text)
    assert steps, f"{block.where()}: console block without a '$ ' command"
    for cmd, expected in steps:
        out = _sh(cmd, work, block.where())
        if expected.strip():
            assert output_matches(out, expected), (
                f"{block.where()}: `{cmd}` printed\n{out}\n--- the page shows ---\n{expected}"
            )


def _run_bash(block: Block, work: Path, ns: dict) -> None:
    if "file" in block.directives:  # a script the next blocks run: written, and parsed by bash -n
        path = work / block.directives["file"]
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(block.text, encoding="utf-8")
        _sh(f"bash -n {path.name}", path.parent, block.where())
        return
    lines = _bash_lines(block.text)
    assert lines, f"{block.where()}: bash block without a command"
    for cmd in lines:
        _sh(cmd, work, block.where())


def _deep_merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        out[k] = _deep_merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


#: The complete scenario a YAML fragment is merged onto (the embedded default satellite).
BASE_SCENARIO = {
    "name": "docs-fragment",
    "satellite": str(ROOT / "configs" / "samsat-218d.yaml"),
    "orbit": {"altitude_km": 300},
    "initial_state": {"alpha_deg": 30, "rates_deg_s": {"x": 0.5, "y": 0, "z": 0}},
    "simulation": {"duration_s": 1000},
}


def _load(path: Path, where: str) -> None:
    from cubesat_res.config import load_scenario
    from cubesat_res.errors import CubesatResError

    try:
        load_scenario(path)
    except CubesatResError as exc:
        raise AssertionError(f"{where}: {exc}") from None


def _run_yaml(block: Block, work: Path, ns: dict) -> None:
    import yaml

    data = yaml.safe_load(block.text)
    assert isinstance(data, dict), f"{block.where()}: YAML block is not a mapping"
    if "ci-steps" in block.directives:  # a CI file: its scripts run in bash, less the install lines
        scripts = [
            "\n".join(line for line in text.splitlines() if not INSTALL.match(line)) for text in _ci_scripts(data)
        ]
        assert any("cubesat-res " in s for s in scripts), f"{block.where()}: CI recipe without a cubesat-res step"
        for script in scripts:
            if script.strip():
                _sh("set -e\n" + script, work, block.where())
        return
    if "file" in block.directives:
        path = work / block.directives["file"]
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(block.text, encoding="utf-8")
        _load(path, block.where())
        return
    frag = work / "_fragments" / f"line{block.line}.yaml"
    frag.parent.mkdir(parents=True, exist_ok=True)
    merged = _deep_merge(BASE_SCENARIO, data)
    # relative paths in the fragment (``../configs/...``) resolve from work/_fragments as from scenarios/
    frag.write_text(yaml.safe_dump(merged, sort_keys=False), encoding="utf-8")
    _load(frag, block.where())


def _ci_scripts(node) -> list[str]:
    """The shell lines of a CI file: values of ``run`` (GitHub) and ``script``/``entry`` (GitLab, pre-commit)."""
    out: list[str] = []
    if isinstance(node, dict):
        for k, v in node.items():
            if k in ("run", "script", "entry"):
                out += [v] if isinstance(v, str) else [x for x in v if isinstance(x, str)]
            else:
                out += _ci_scripts(v)
    elif isinstance(node, list):
        for v in node:
            out += _ci_scripts(v)
    return out


def _run_json(block: Block, work: Path, ns: dict) -> None:
    try:
        json.loads(block.text)
    except json.JSONDecodeError as exc:
        raise AssertionError(f"{block.where()}: not JSON: {exc}") from None


def _run_python(block: Block, work: Path, ns: dict) -> None:
    cwd = os.getcwd()
    os.chdir(work)
    try:
        exec(compile(block.text, block.where(), "exec"), ns)  # noqa: S102 - the page's own example
    finally:
        os.chdir(cwd)


RUNNERS = {
    "text": None,
    "console": _run_console,
    "bash": _run_bash,
    "yaml": _run_yaml,
    "json": _run_json,
    "python": _run_python,
}


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def run_page(page: Path, work: Path, *, include_slow: bool) -> None:
    work.mkdir(parents=True, exist_ok=True)
    for name in LINKED:
        if not (work / name).exists():
            (work / name).symlink_to(ROOT / name, target_is_directory=True)
    ns: dict = {"__name__": "__docs__"}
    for block in blocks(page):
        if block.skipped or (block.slow and not include_slow):
            continue
        RUNNERS[block.lang](block, work, ns)
        if "png" in block.directives:
            committed, _, produced = block.directives["png"].partition(" from ")
            committed_path, produced_path = page.parent / committed.strip(), work / produced.strip()
            assert produced_path.exists(), f"{block.where()}: {produced} not written"
            assert committed_path.exists(), f"{block.where()}: {committed} not committed"
            assert _png_size(produced_path) == _png_size(committed_path), (
                f"{block.where()}: {produced} is {_png_size(produced_path)} px, the committed "
                f"{committed} {_png_size(committed_path)} px: regenerate it"
            )
