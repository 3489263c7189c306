"""Checks of written MCAP files besides the spec-level :func:`mcap_doctor.doctor`.

- :func:`library_problems` reads the file with the ``mcap`` package twice — through the summary and its
  chunk indexes, and record by record with ``validate_crcs=True`` — and compares the two readings with
  each other and with the statistics (per-channel counts, start and end times, chunk count);
- :func:`schema_problems` lists what Foxglove's JSON-schema parser would reject;
- :func:`assert_sound` is what every MCAP the commands write must pass.
"""

from __future__ import annotations

import json
from collections import Counter

from mcap_doctor import doctor


def library_problems(path) -> list[str]:
    """Read ``path`` with the ``mcap`` package through the summary (chunk indexes) and record by record with
    ``validate_crcs=True``; what differs between the two readings and from the statistics."""
    from mcap.reader import make_reader
    from mcap.records import Chunk, Message
    from mcap.stream_reader import StreamReader, breakup_chunk

    problems = []
    try:
        with open(path, "rb") as fh:
            reader = make_reader(fh, validate_crcs=True)
            summary = reader.get_summary()
            indexed = [
                (m.channel_id, m.sequence, m.log_time, m.publish_time, bytes(m.data))
                for _, _, m in reader.iter_messages(log_time_order=False)
            ]
        streamed, chunks = [], 0
        with open(path, "rb") as fh:
            for rec in StreamReader(fh, validate_crcs=True, emit_chunks=True).records:
                inner = [rec]
                if isinstance(rec, Chunk):
                    chunks += 1
                    inner = breakup_chunk(rec, validate_crc=True)
                streamed += [
                    (m.channel_id, m.sequence, m.log_time, m.publish_time, bytes(m.data))
                    for m in inner
                    if isinstance(m, Message)
                ]
    except Exception as exc:  # noqa: BLE001 - any reader error is a finding
        return [f"mcap reader: {type(exc).__name__}: {exc}"]
    if summary is None or summary.statistics is None:
        return ["mcap reader: no summary with statistics"]
    if sorted(indexed) != sorted(streamed):
        problems.append(
            f"indexed reading ({len(indexed)} messages) differs from the record-by-record reading ({len(streamed)})"
        )
    st = summary.statistics
    counts = dict(Counter(m[0] for m in streamed))
    times = [m[2] for m in streamed]
    stored_counts = {c: n for c, n in st.channel_message_counts.items() if n}
    for key, stored, actual in (
        ("channel_message_counts", stored_counts, counts),
        ("message_count", st.message_count, len(streamed)),
        ("message_start_time", st.message_start_time, min(times, default=0)),
        ("message_end_time", st.message_end_time, max(times, default=0)),
        ("chunk_count", st.chunk_count, chunks),
        ("chunk indexes", len(summary.chunk_indexes), chunks),
    ):
        if stored != actual:
            problems.append(f"statistics {key} {stored} != {actual} read")
    return problems


# -- schemas -----------------------------------------------------------------------------
_FIELD_TYPES = {"boolean", "string", "number", "integer", "object", "array"}
_ITEM_TYPES = {"boolean", "string", "number", "integer", "object"}


def schema_problems(schema: dict, where: str = "") -> list[str]:
    """What Foxglove's JSON-schema parser (jsonschema → message definition) rejects, plus objects without
    properties: every object has ``"type": "object"`` (a string, not a type array) and non-empty
    ``properties``; every field has one ``type`` of boolean, string (no contentEncoding but base64),
    number, integer, object or array (of one of those but array), or is an enum ``oneOf`` of numeric
    ``const``s; no ``$ref`` (Foxglove does not resolve references)."""
    out = []
    if "$ref" in schema:
        out.append(f"{where or '(root)'}: $ref is not resolved by Foxglove")
    if schema.get("type") != "object":
        out.append(f"{where or '(root)'}: type must be the string 'object', got {schema.get('type')!r}")
    props = schema.get("properties")
    if not isinstance(props, dict) or not props:
        out.append(f"{where or '(root)'}: an object without properties")
        return out
    for name, field in props.items():
        here = f"{where}.{name}" if where else name
        if not isinstance(field, dict):
            out.append(f"{here}: not a schema")
            continue
        if "$ref" in field:
            out.append(f"{here}: $ref is not resolved by Foxglove")
            continue
        if "oneOf" in field:
            if not all(
                isinstance(a, dict)
                and isinstance(a.get("const"), (int, float))
                and not isinstance(a.get("const"), bool)
                for a in field["oneOf"]
            ):
                out.append(f"{here}: oneOf alternatives must all be numeric consts")
            continue
        t = field.get("type")
        if not isinstance(t, str) or t not in _FIELD_TYPES:
            out.append(f"{here}: type must be one of {sorted(_FIELD_TYPES)}, got {t!r}")
            continue
        if t == "string" and field.get("contentEncoding") not in (None, "base64"):
            out.append(f"{here}: contentEncoding {field['contentEncoding']!r} not supported")
        elif t == "object":
            out += schema_problems(field, here)
        elif t == "array":
            items = field.get("items")
            it = items.get("type") if isinstance(items, dict) else None
            if not isinstance(items, dict) or "$ref" in items or not isinstance(it, str) or it not in _ITEM_TYPES:
                out.append(f"{here}: array items must have one type of {sorted(_ITEM_TYPES)}, got {it!r}")
            elif it == "object":
                out += schema_problems(items, here + "[]")
            elif it == "string" and items.get("contentEncoding") is not None:
                out.append(f"{here}[]: contentEncoding not supported in arrays")
    return out


def assert_sound(path) -> None:
    """What every MCAP the commands write must pass: :func:`doctor`, :func:`library_problems`,
    :func:`schema_problems` of every schema, and a header naming the tool and its version."""
    from mcap.reader import make_reader

    from cubesat_res import __version__

    problems = doctor(path) + library_problems(path)
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        header, summary = reader.get_header(), reader.get_summary()
    problems += [f"schema {s.name}: {p}" for s in summary.schemas.values() for p in schema_problems(json.loads(s.data))]
    if header.library != f"cubesat-res {__version__}":
        problems.append(f"Header.library {header.library!r} does not carry the version")
    assert not problems, "\n".join(problems)
