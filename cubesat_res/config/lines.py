"""Line numbers of fields in a YAML file (for annotations that point at the line of a requirement)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Optional


def field_lines(path: str | Path, *fields: str) -> dict[str, int]:
    """1-based line of each dotted field (``"requirements.spin_deg_s"``) found in the file's top mapping.

    A field that is absent maps to the line of its nearest present parent (``requirements``), else it is
    left out. The file is parsed by :func:`yaml.compose` (node marks), not loaded; a file that does not
    parse gives an empty mapping.
    """
    import yaml

    try:
        root = yaml.compose(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return {}
    out: dict[str, int] = {}
    for dotted in fields:
        line = _line(root, dotted.split("."))
        if line is not None:
            out[dotted] = line
    return out


def _line(node: Any, keys: list[str]) -> Optional[int]:
    import yaml

    found: Optional[int] = None
    for key in keys:
        if not isinstance(node, yaml.MappingNode):
            return found
        match = next(((k, v) for k, v in node.value if isinstance(k, yaml.ScalarNode) and k.value == key), None)
        if match is None:
            return found
        found = match[0].start_mark.line + 1
        node = match[1]
    return found
