"""A spec-level MCAP checker for the tests, written from the MCAP specification (https://mcap.dev/spec).

:func:`doctor` parses a file record by record (opcode, uint64 length, content) without the ``mcap``
package and returns every problem it finds, as one line each (empty list: the file is sound). It checks
what the official ``mcap doctor`` checks — magic, header, data end and footer present, records allowed
where they appear, schema and channel references and duplicates, chunk times and sizes against their
chunk index, statistics against the messages — and, beyond it:

- every CRC (chunk ``uncompressed_crc``, attachment ``crc``, ``data_section_crc``, ``summary_crc``), and,
  with ``require_crcs``, that none is 0 (unset);
- the message indexes: after each chunk exactly one per channel in the chunk, each entry pointing at a
  Message record of that channel and log time, every message indexed once, entries in time order; the
  chunk index's ``message_index_offsets`` and ``message_index_length`` against those records;
- summary grouped by opcode, summary offsets against the groups, ``footer.summary_start``;
- attachment and metadata indexes against their records.

The checks through the ``mcap`` package and of the schemas are in ``tests/outputs/mcap_checks.py``.
"""

from __future__ import annotations

import struct
import zlib
from collections import Counter, defaultdict
from pathlib import Path

MAGIC = b"\x89MCAP0\r\n"
HEADER, FOOTER, SCHEMA, CHANNEL, MESSAGE, CHUNK, MESSAGE_INDEX, CHUNK_INDEX = 1, 2, 3, 4, 5, 6, 7, 8
ATTACHMENT, ATTACHMENT_INDEX, STATISTICS, METADATA, METADATA_INDEX, SUMMARY_OFFSET, DATA_END = 9, 10, 11, 12, 13, 14, 15
DATA_OPS = {SCHEMA, CHANNEL, MESSAGE, ATTACHMENT, CHUNK, MESSAGE_INDEX, METADATA, DATA_END}
SUMMARY_OPS = {SCHEMA, CHANNEL, CHUNK_INDEX, ATTACHMENT_INDEX, METADATA_INDEX, STATISTICS}
CHUNK_OPS = {SCHEMA, CHANNEL, MESSAGE}


class _Cursor:
    """Little-endian reader of one record's content (the spec's serialisation)."""

    def __init__(self, data: bytes):
        self.data, self.pos = data, 0

    def take(self, n: int) -> bytes:
        if self.pos + n > len(self.data):
            raise ValueError(f"field runs past the record end ({self.pos + n} > {len(self.data)})")
        out = self.data[self.pos : self.pos + n]
        self.pos += n
        return out

    def u(self, fmt: str) -> int:
        return struct.unpack("<" + fmt, self.take(struct.calcsize(fmt)))[0]

    def string(self) -> str:
        return self.take(self.u("I")).decode("utf-8")

    def bytes4(self) -> bytes:
        return self.take(self.u("I"))

    def bytes8(self) -> bytes:
        return self.take(self.u("Q"))

    def map(self, key, value) -> dict:
        n = self.u("I")
        end = self.pos + n
        out = {}
        while self.pos < end:
            k = key(self)
            out[k] = value(self)
        if self.pos != end:
            raise ValueError("map runs past its byte length")
        return out


def _u16(c):
    return c.u("H")


def _u64(c):
    return c.u("Q")


def _str(c):
    return c.string()


def parse(op: int, content: bytes) -> dict:
    """The fields of one record (names as in the specification)."""
    c = _Cursor(content)
    if op == HEADER:
        return {"profile": c.string(), "library": c.string()}
    if op == FOOTER:
        return {"summary_start": c.u("Q"), "summary_offset_start": c.u("Q"), "summary_crc": c.u("I")}
    if op == SCHEMA:
        return {"id": c.u("H"), "name": c.string(), "encoding": c.string(), "data": c.bytes4()}
    if op == CHANNEL:
        return {
            "id": c.u("H"),
            "schema_id": c.u("H"),
            "topic": c.string(),
            "message_encoding": c.string(),
            "metadata": c.map(_str, _str),
        }
    if op == MESSAGE:
        return {
            "channel_id": c.u("H"),
            "sequence": c.u("I"),
            "log_time": c.u("Q"),
            "publish_time": c.u("Q"),
            "data": content[c.pos :],
        }
    if op == CHUNK:
        r = {
            "message_start_time": c.u("Q"),
            "message_end_time": c.u("Q"),
            "uncompressed_size": c.u("Q"),
            "uncompressed_crc": c.u("I"),
            "compression": c.string(),
        }
        r["records"] = c.bytes8()
        return r
    if op == MESSAGE_INDEX:
        cid = c.u("H")
        n = c.u("I")
        if n % 16:
            raise ValueError("message index array length is not a multiple of 16")
        raw = c.take(n)
        return {"channel_id": cid, "records": [struct.unpack_from("<QQ", raw, 16 * i) for i in range(n // 16)]}
    if op == CHUNK_INDEX:
        return {
            "message_start_time": c.u("Q"),
            "message_end_time": c.u("Q"),
            "chunk_start_offset": c.u("Q"),
            "chunk_length": c.u("Q"),
            "message_index_offsets": c.map(_u16, _u64),
            "message_index_length": c.u("Q"),
            "compression": c.string(),
            "compressed_size": c.u("Q"),
            "uncompressed_size": c.u("Q"),
        }
    if op == ATTACHMENT:
        r = {
            "log_time": c.u("Q"),
            "create_time": c.u("Q"),
            "name": c.string(),
            "media_type": c.string(),
            "data": c.bytes8(),
        }
        r["crc_end"] = c.pos
        r["crc"] = c.u("I")
        return r
    if op == ATTACHMENT_INDEX:
        return {
            "offset": c.u("Q"),
            "length": c.u("Q"),
            "log_time": c.u("Q"),
            "create_time": c.u("Q"),
            "data_size": c.u("Q"),
            "name": c.string(),
            "media_type": c.string(),
        }
    if op == STATISTICS:
        return {
            "message_count": c.u("Q"),
            "schema_count": c.u("H"),
            "channel_count": c.u("I"),
            "attachment_count": c.u("I"),
            "metadata_count": c.u("I"),
            "chunk_count": c.u("I"),
            "message_start_time": c.u("Q"),
            "message_end_time": c.u("Q"),
            "channel_message_counts": c.map(_u16, _u64),
        }
    if op == METADATA:
        return {"name": c.string(), "metadata": c.map(_str, _str)}
    if op == METADATA_INDEX:
        return {"offset": c.u("Q"), "length": c.u("Q"), "name": c.string()}
    if op == SUMMARY_OFFSET:
        return {"group_opcode": c.u("B"), "group_start": c.u("Q"), "group_length": c.u("Q")}
    if op == DATA_END:
        return {"data_section_crc": c.u("I")}
    return {}


def records(buf: bytes, start: int, end: int):
    """``(offset, opcode, content)`` of the records in ``buf[start:end]``; raises ValueError on a torn record."""
    pos = start
    while pos < end:
        if pos + 9 > end:
            raise ValueError(f"torn record header at {pos}")
        op, n = buf[pos], struct.unpack_from("<Q", buf, pos + 1)[0]
        if pos + 9 + n > end:
            raise ValueError(f"record at {pos} (opcode 0x{op:02x}) runs past {end}")
        yield pos, op, buf[pos + 9 : pos + 9 + n]
        pos += 9 + n


def _decompress(chunk: dict) -> bytes:
    if chunk["compression"] == "":
        return chunk["records"]
    if chunk["compression"] == "zstd":
        import zstandard

        return zstandard.ZstdDecompressor().decompress(chunk["records"], max_output_size=chunk["uncompressed_size"])
    raise ValueError(f"unsupported compression {chunk['compression']!r}")


class _Doctor:
    def __init__(self, buf: bytes, require_crcs: bool):
        self.buf, self.require_crcs, self.problems = buf, require_crcs, []
        self.schemas, self.channels = {}, {}  # id -> record (data section, chunks)
        self.summary_schemas, self.summary_channels = {}, {}
        self.messages = []  # (channel_id, log_time, chunk offset or None)
        self.chunks = {}  # file offset -> (record length, fields, [message index offsets], index length)
        self.attachments, self.metadata = {}, {}
        self.chunk_indexes, self.attachment_indexes, self.metadata_indexes, self.statistics = [], [], [], []

    def bad(self, text: str) -> None:
        self.problems.append(text)

    def crc(self, what: str, stored: int, actual: int) -> None:
        if stored == 0:
            if self.require_crcs:
                self.bad(f"{what}: CRC is 0 (not written)")
        elif stored != actual:
            self.bad(f"{what}: CRC mismatch (stored {stored:#010x}, computed {actual:#010x})")

    # -- definitions ----------------------------------------------------------------------
    def schema(self, r: dict, where: dict, place: str) -> None:
        if r["id"] == 0:
            self.bad(f"{place}: Schema id 0 is reserved")
        old = where.get(r["id"])
        if old is not None and old != r:
            self.bad(f"{place}: Schema {r['id']} redefined with different content")
        where[r["id"]] = r
        if place != "summary" and r["id"] in self.summary_schemas and self.summary_schemas[r["id"]] != r:
            self.bad(f"{place}: Schema {r['id']} differs from its summary copy")

    def channel(self, r: dict, where: dict, place: str, schemas: dict) -> None:
        if r["schema_id"] != 0 and r["schema_id"] not in schemas:
            self.bad(f"{place}: Channel {r['id']} references unknown Schema {r['schema_id']}")
        old = where.get(r["id"])
        if old is not None and old != r:
            self.bad(f"{place}: Channel {r['id']} redefined with different content")
        where[r["id"]] = r

    def message(self, r: dict, place: str, chunk_offset) -> None:
        if r["channel_id"] not in self.channels:
            self.bad(f"{place}: Message on channel {r['channel_id']} before its Channel record")
        self.messages.append((r["channel_id"], r["log_time"], chunk_offset))

    # -- chunks and their message indexes -------------------------------------------------
    def chunk(self, offset: int, length: int, r: dict, following: list) -> None:
        place = f"Chunk at {offset}"
        try:
            data = _decompress(r)
        except Exception as exc:  # noqa: BLE001 - any decoder error is a broken chunk
            self.bad(f"{place}: cannot decompress ({type(exc).__name__}: {exc})")
            return
        if len(data) != r["uncompressed_size"]:
            self.bad(f"{place}: uncompressed size {len(data)} != uncompressed_size {r['uncompressed_size']}")
        self.crc(place, r["uncompressed_crc"], zlib.crc32(data))
        inner = {}  # offset in chunk -> (channel, log time)
        try:
            for pos, op, content in records(data, 0, len(data)):
                if op not in CHUNK_OPS:
                    self.bad(f"{place}: record opcode 0x{op:02x} not allowed in a chunk")
                    continue
                rec = parse(op, content)
                if op == SCHEMA:
                    self.schema(rec, self.schemas, place)
                elif op == CHANNEL:
                    self.channel(rec, self.channels, place, self.schemas)
                else:
                    self.message(rec, place, offset)
                    inner[pos] = (rec["channel_id"], rec["log_time"])
        except (ValueError, UnicodeDecodeError, struct.error) as exc:
            self.bad(f"{place}: malformed records ({exc})")
            return
        times = [t for _, t in inner.values()]
        if times and (r["message_start_time"], r["message_end_time"]) != (min(times), max(times)):
            self.bad(
                f"{place}: message_start/end_time {r['message_start_time']}..{r['message_end_time']} != "
                f"messages {min(times)}..{max(times)}"
            )
        # the Message Index records right after the chunk: exactly one per channel with messages in it
        per_channel = defaultdict(set)
        for pos, (cid, t) in inner.items():
            per_channel[cid].add(pos)
        seen = {}
        for mi_offset, mi in following:
            cid = mi["channel_id"]
            if cid in seen:
                self.bad(f"{place}: two MessageIndex records for channel {cid}")
            seen[cid] = mi_offset
            entries = mi["records"]
            if [t for t, _ in entries] != sorted(t for t, _ in entries):
                self.bad(f"{place}: MessageIndex of channel {cid} not in log-time order")
            for t, off in entries:
                got = inner.get(off)
                if got is None:
                    self.bad(
                        f"{place}: MessageIndex entry of channel {cid} at chunk offset {off} "
                        f"does not point at a Message record"
                    )
                    break
                if got != (cid, t):
                    self.bad(
                        f"{place}: MessageIndex entry (channel {cid}, time {t}) points at a message of "
                        f"channel {got[0]}, time {got[1]}"
                    )
                    break
            offsets = [off for _, off in entries]
            mine = per_channel.get(cid, set())
            if len(set(offsets)) != len(offsets):
                self.bad(f"{place}: MessageIndex of channel {cid} lists a message twice")
            elif set(offsets) != mine:
                self.bad(
                    f"{place}: MessageIndex of channel {cid} lists {len(offsets)} offsets, of which "
                    f"{len(set(offsets) & mine)} are the chunk's {len(mine)} messages on that channel"
                )
        for cid in sorted(set(per_channel) - set(seen)):
            self.bad(f"{place}: no MessageIndex record for channel {cid} (spec: one per channel in the chunk)")
        index_length = sum(9 + len(self.buf_record(o)) for o, _ in following)
        self.chunks[offset] = (length, r, seen, index_length)

    def buf_record(self, offset: int) -> bytes:
        return self.buf[offset + 9 : offset + 9 + struct.unpack_from("<Q", self.buf, offset + 1)[0]]

    # -- the file -------------------------------------------------------------------------
    def run(self) -> list[str]:
        buf = self.buf
        if len(buf) < 2 * len(MAGIC) + 9 + 29 or buf[:8] != MAGIC:
            return ["leading magic missing (not an MCAP file)"]
        if buf[-8:] != MAGIC:
            return ["trailing magic missing (a truncated file)"]
        footer_at = len(buf) - 8 - 29
        if buf[footer_at] != FOOTER or struct.unpack_from("<Q", buf, footer_at + 1)[0] != 20:
            return ["no Footer record before the trailing magic"]
        footer = parse(FOOTER, buf[footer_at + 9 : footer_at + 29])
        try:
            recs = list(records(buf, 8, footer_at))
        except ValueError as exc:
            return [f"record structure broken: {exc}"]
        if not recs or recs[0][1] != HEADER:
            self.bad("the first record is not a Header")
        else:
            header = parse(HEADER, recs[0][2])
            if not header["library"]:
                self.bad("Header.library is empty")
        ends = [i for i, (_, op, _) in enumerate(recs) if op == DATA_END]
        if len(ends) != 1:
            return self.problems + [f"{len(ends)} DataEnd records (spec: exactly one, closing the data section)"]
        k = ends[0]
        data_end_at = recs[k][0]
        self.crc("data section", parse(DATA_END, recs[k][2])["data_section_crc"], zlib.crc32(buf[:data_end_at]))
        summary_at = data_end_at + 9 + len(recs[k][2])
        self.data_section(recs[1:k])
        self.summary(recs[k + 1 :], footer, summary_at, footer_at)
        self.cross_check()
        return self.problems

    def data_section(self, recs) -> None:
        i = 0
        while i < len(recs):
            offset, op, content = recs[i]
            place = f"record at {offset}"
            if op not in DATA_OPS:
                self.bad(f"{place}: opcode 0x{op:02x} not allowed in the data section")
                i += 1
                continue
            try:
                r = parse(op, content)
            except (ValueError, UnicodeDecodeError, struct.error) as exc:
                self.bad(f"{place}: malformed opcode 0x{op:02x} record ({exc})")
                i += 1
                continue
            if op == SCHEMA:
                self.schema(r, self.schemas, place)
            elif op == CHANNEL:
                self.channel(r, self.channels, place, self.schemas)
            elif op == MESSAGE:
                self.message(r, place, None)
            elif op == CHUNK:
                following = []
                while i + 1 < len(recs) and recs[i + 1][1] == MESSAGE_INDEX:
                    i += 1
                    following.append((recs[i][0], parse(MESSAGE_INDEX, recs[i][2])))
                self.chunk(offset, 9 + len(content), r, following)
            elif op == MESSAGE_INDEX:
                self.bad(f"{place}: MessageIndex not directly after a chunk")
            elif op == ATTACHMENT:
                self.crc(f"Attachment {r['name']!r}", r["crc"], zlib.crc32(content[: r["crc_end"]]))
                self.attachments[offset] = (9 + len(content), r)
            elif op == METADATA:
                self.metadata[offset] = (9 + len(content), r)
            i += 1

    def summary(self, recs, footer: dict, summary_at: int, footer_at: int) -> None:
        offsets_at = footer["summary_offset_start"] or footer_at
        if footer["summary_start"] not in (0, summary_at) and recs:
            self.bad(f"Footer.summary_start {footer['summary_start']} != end of DataEnd {summary_at}")
        if recs:
            self.crc("summary", footer["summary_crc"], zlib.crc32(self.buf[summary_at : footer_at + 9 + 16]))
        groups, order = {}, []
        stats_before_channels = False
        for offset, op, content in recs:
            place = f"summary record at {offset}"
            if offset >= offsets_at:
                if op != SUMMARY_OFFSET:
                    self.bad(f"{place}: opcode 0x{op:02x} in the summary offset section")
                    continue
                try:
                    so = parse(op, content)
                except (ValueError, struct.error) as exc:
                    self.bad(f"{place}: malformed SummaryOffset ({exc})")
                    continue
                if so["group_opcode"] in groups:
                    self.bad(f"{place}: two SummaryOffset records for opcode 0x{so['group_opcode']:02x}")
                groups[so["group_opcode"]] = (so["group_start"], so["group_length"])
                continue
            if op not in SUMMARY_OPS:
                self.bad(f"{place}: opcode 0x{op:02x} not allowed in the summary section")
                continue
            if not order or order[-1][0] != op:
                if any(o == op for o, _, _ in order):
                    self.bad(f"{place}: summary not grouped by opcode (0x{op:02x} appears twice)")
                order.append([op, offset, 0])
            order[-1][2] = offset + 9 + len(content) - order[-1][1]
            try:
                r = parse(op, content)
            except (ValueError, UnicodeDecodeError, struct.error) as exc:
                self.bad(f"{place}: malformed opcode 0x{op:02x} record ({exc})")
                continue
            if op == SCHEMA:
                self.schema(r, self.summary_schemas, "summary")
            elif op == CHANNEL:
                self.channel(r, self.summary_channels, "summary", self.summary_schemas)
                if self.statistics:
                    stats_before_channels = True
            elif op == CHUNK_INDEX:
                self.chunk_indexes.append(r)
            elif op == ATTACHMENT_INDEX:
                self.attachment_indexes.append(r)
            elif op == METADATA_INDEX:
                self.metadata_indexes.append(r)
            elif op == STATISTICS:
                self.statistics.append(r)
        if stats_before_channels:
            self.bad("summary: a Channel record after the Statistics record")
        for op, start, length in order:
            if groups.get(op) != (start, length):
                self.bad(
                    f"summary: group 0x{op:02x} at {start} (+{length}) but its SummaryOffset says {groups.get(op)}"
                )
        for op in set(groups) - {o for o, _, _ in order}:
            self.bad(f"summary: SummaryOffset for opcode 0x{op:02x}, which has no records")

    def cross_check(self) -> None:
        # every schema and channel of an indexed chunk has its copy in the summary
        if self.chunk_indexes:
            for cid in {c for c, _, off in self.messages if off is not None}:
                if cid not in self.summary_channels:
                    self.bad(f"channel {cid} of an indexed chunk missing from the summary")
                elif self.summary_channels[cid] != self.channels.get(cid):
                    self.bad(f"channel {cid}: summary copy differs from the data section")
            for sid in {c["schema_id"] for c in self.summary_channels.values()} - {0}:
                if self.summary_schemas.get(sid) != self.schemas.get(sid):
                    self.bad(f"schema {sid}: summary copy missing or different")
        # chunk indexes: one per chunk, each pointing at it, with its times, sizes and message indexes
        by_offset = {}
        for ci in self.chunk_indexes:
            off = ci["chunk_start_offset"]
            if off in by_offset:
                self.bad(f"two chunk indexes for the chunk at {off}")
            by_offset[off] = ci
            if off not in self.chunks:
                self.bad(f"chunk index points to offset {off}, where there is no chunk")
                continue
            length, ch, index_offsets, index_length = self.chunks[off]
            for key, actual in (
                ("chunk_length", length),
                ("message_start_time", ch["message_start_time"]),
                ("message_end_time", ch["message_end_time"]),
                ("compression", ch["compression"]),
                ("compressed_size", len(ch["records"])),
                ("uncompressed_size", ch["uncompressed_size"]),
                ("message_index_offsets", index_offsets),
                ("message_index_length", index_length),
            ):
                if ci[key] != actual:
                    self.bad(f"chunk index of the chunk at {off}: {key} {ci[key]} != {actual}")
        if self.chunk_indexes:
            for off in sorted(set(self.chunks) - set(by_offset)):
                self.bad(f"chunk at {off} has no chunk index")
        # statistics against what the file holds
        if len(self.statistics) > 1:
            self.bad("more than one Statistics record")
        if self.statistics:
            s = self.statistics[0]
            counts = Counter(c for c, _, _ in self.messages)
            times = [t for _, t, _ in self.messages]
            actual = {
                "message_count": len(self.messages),
                "schema_count": len(set(self.schemas) - {0}),
                "channel_count": len(self.channels),
                "attachment_count": len(self.attachments),
                "metadata_count": len(self.metadata),
                "chunk_count": len(self.chunks),
                "message_start_time": min(times, default=0),
                "message_end_time": max(times, default=0),
            }
            for key, value in actual.items():
                if s[key] != value:
                    self.bad(f"Statistics.{key} {s[key]} != {value} in the file")
            stored = {c: n for c, n in s["channel_message_counts"].items() if n}  # a 0 entry: a silent channel
            if s["channel_message_counts"] and stored != dict(counts):
                self.bad(f"Statistics.channel_message_counts {s['channel_message_counts']} != {dict(counts)}")
        # attachment and metadata indexes
        for kind, found, indexes in (
            ("attachment", self.attachments, self.attachment_indexes),
            ("metadata", self.metadata, self.metadata_indexes),
        ):
            listed = {ix["offset"]: ix for ix in indexes}
            for off, (length, r) in found.items():
                ix = listed.get(off)
                if ix is None:
                    self.bad(f"{kind} {r['name']!r} at {off} has no index record")
                    continue
                expect = {"length": length, "name": r["name"]}
                if kind == "attachment":
                    expect.update(
                        log_time=r["log_time"],
                        create_time=r["create_time"],
                        data_size=len(r["data"]),
                        media_type=r["media_type"],
                    )
                for key, value in expect.items():
                    if ix[key] != value:
                        self.bad(f"{kind} index of {r['name']!r}: {key} {ix[key]!r} != {value!r}")
            for off in set(listed) - set(found):
                self.bad(f"{kind} index points to {off}, where there is no {kind} record")


def doctor(path, *, require_crcs: bool = True) -> list[str]:
    """Every spec violation in the MCAP file ``path`` (one line each; empty: sound)."""
    return _Doctor(Path(path).read_bytes(), require_crcs).run()
