"""The byte layout of MCAP records that :class:`cubesat_res.outputs.mcap.writer.McapLog` writes itself.

After the MCAP specification (https://mcap.dev/spec): the message records of a chunk packed with numpy (so a
block of N messages costs no per-message Python beyond its JSON), the ``MessageIndex`` records of a chunk, and
the summary section with its offsets and the footer. CRC-32 (``zlib.crc32``): a chunk's ``uncompressed_crc``
and the footer's ``summary_crc`` (from the start of the summary to the footer's ``summary_offset_start``).
The other records are serialised by the ``mcap`` package's record classes.
"""

from __future__ import annotations

import struct
import zlib
from typing import Any

import numpy as np

MAGIC = b"\x89MCAP0\r\n"
_MESSAGE_HEADER = np.dtype(
    [("op", "u1"), ("len", "<u8"), ("channel", "<u2"), ("seq", "<u4"), ("log", "<u8"), ("pub", "<u8")]
)  # opcode 0x05; len = 22 + payload (spec: Message)
_INDEX_ENTRY = np.dtype([("log", "<u8"), ("offset", "<u8")])


def message_records(
    cid: np.ndarray, lt: np.ndarray, seq: np.ndarray, payloads: list[bytes]
) -> tuple[bytes, np.ndarray]:
    """The ``Message`` records of one chunk (log time = publish time) and their offsets in it.

    Parameters
    ----------
    cid, lt, seq : numpy.ndarray, shape (n,)
        Channel id, log time [ns] and sequence number of each message, in chunk order.
    payloads : list of bytes
        The JSON payloads.

    Returns
    -------
    tuple
        (the records, concatenated; the offset of each record in them [bytes], uint64).
    """
    n = cid.size
    lengths = np.fromiter(map(len, payloads), dtype=np.int64, count=n)
    head = np.empty(n, dtype=_MESSAGE_HEADER)
    head["op"], head["len"], head["channel"], head["seq"], head["log"], head["pub"] = (
        5,
        lengths + 22,
        cid,
        seq,
        lt,
        lt,
    )
    hb = head.tobytes()
    records = b"".join([hb[31 * i : 31 * i + 31] + p for i, p in enumerate(payloads)])
    offsets = np.concatenate([[0], np.cumsum(lengths + 31)[:-1]]).astype(np.uint64)
    return records, offsets


def message_indexes(
    cid: np.ndarray, lt: np.ndarray, offsets: np.ndarray, start: int
) -> tuple[list[bytes], dict[int, int]]:
    """The ``MessageIndex`` records of one chunk (one per channel, in channel order) and their file offsets.

    Parameters
    ----------
    cid, lt, offsets : numpy.ndarray, shape (n,)
        Channel id, log time [ns] and offset in the uncompressed chunk of each message, in chunk order.
    start : int
        File offset of the first record [bytes].
    """
    parts, where, pos = [], {}, int(start)
    for c in np.unique(cid).tolist():
        m = cid == c
        entries = np.empty(int(np.count_nonzero(m)), dtype=_INDEX_ENTRY)
        entries["log"], entries["offset"] = lt[m], offsets[m]
        body = struct.pack("<HI", c, entries.nbytes) + entries.tobytes()
        rec = b"\x07" + struct.pack("<Q", len(body)) + body  # opcode 0x07 MessageIndex
        where[int(c)] = pos
        pos += len(rec)
        parts.append(rec)
    return parts, where


def chunk_records(
    compressed: bytes, records: bytes, cid: np.ndarray, lt: np.ndarray, offsets: np.ndarray, start: int
) -> tuple[bytes, bytes, Any]:
    """One ``Chunk`` record (zstd) with its ``MessageIndex`` records, and its ``ChunkIndex`` for the summary.

    Parameters
    ----------
    compressed, records : bytes
        The chunk's message records, zstd-compressed and as they are (:func:`message_records`).
    cid, lt, offsets : numpy.ndarray, shape (n,)
        Channel id, log time [ns] and offset in ``records`` of each message, in chunk order.
    start : int
        File offset at which the chunk is written [bytes].

    Returns
    -------
    tuple
        (the chunk record, its message index records, the ``mcap.records.ChunkIndex``).
    """
    from mcap.data_stream import RecordBuilder
    from mcap.records import Chunk, ChunkIndex

    t0, t1 = int(lt.min()), int(lt.max())
    rb = RecordBuilder()
    Chunk(
        compression="zstd",
        data=compressed,
        message_start_time=t0,
        message_end_time=t1,
        uncompressed_crc=zlib.crc32(records),
        uncompressed_size=len(records),
    ).write(rb)
    chunk = rb.end()
    parts, index_offsets = message_indexes(cid, lt, offsets, start + len(chunk))
    index = ChunkIndex(
        message_start_time=t0,
        message_end_time=t1,
        chunk_start_offset=start,
        chunk_length=len(chunk),
        message_index_offsets=index_offsets,
        message_index_length=sum(map(len, parts)),
        compression="zstd",
        compressed_size=len(compressed),
        uncompressed_size=len(records),
    )
    return chunk, b"".join(parts), index


def summary_and_footer(summary_start: int, groups: list[tuple[Any, list[Any]]]) -> bytes:
    """The summary section, its ``SummaryOffset`` records, the footer and the closing magic.

    Parameters
    ----------
    summary_start : int
        File offset of the summary section (right after ``DataEnd``) [bytes].
    groups : list of (Opcode, list of records)
        The summary's record groups in file order (schemas, channels, statistics, the indexes); an empty
        group is left out.
    """
    from mcap.data_stream import RecordBuilder
    from mcap.opcode import Opcode
    from mcap.records import SummaryOffset

    rb = RecordBuilder()
    summary, offsets = b"", []
    for opcode, records in groups:
        if not records:
            continue
        for r in records:
            r.write(rb)
        group = rb.end()
        offsets.append(
            SummaryOffset(group_opcode=opcode, group_start=summary_start + len(summary), group_length=len(group))
        )
        summary += group
    offset_start = summary_start + len(summary)
    for g in offsets:
        g.write(rb)
    summary += rb.end()
    # Footer: summary_start, summary_offset_start, then the CRC of the summary up to and with those fields
    footer_head = bytes([Opcode.FOOTER]) + struct.pack("<QQQ", 20, summary_start, offset_start)
    crc = zlib.crc32(footer_head, zlib.crc32(summary))
    return summary + footer_head + struct.pack("<I", crc) + MAGIC
