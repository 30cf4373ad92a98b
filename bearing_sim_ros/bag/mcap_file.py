"""One MCAP file, written record by record (the MCAP specification, mcap.dev/spec).

The package writes its own files rather than through the ``mcap`` library's Writer so that a
chunk's compression level is chosen here (issue "Speed where users wait", item 2): the
library compresses every chunk with ``zstandard.compress`` at zstd's level 3, while the MCAP
C++ writer that rosbag2's MCAP storage plugin uses maps its ``CompressionLevel::Default`` to
zstd level 1 (mcap cpp/mcap/include/mcap/writer.inl, ``ZStdCompressionLevel``). Level 1
costs about half as much CPU on the bearing's float32 samples for 1 % larger chunks
(docs/benchmarks.md); at 2 MHz the compression is the record's bottleneck. The chunk's bytes
are also handled once: the records go into one buffer, its CRC-32 and its compressed form
are taken from it and written straight to the file.

The layout is the ``mcap`` library's Writer's, record for record: schemas and channels
inside the chunk where they are registered, metadata records between chunks, the summary
with every group and its summary offset, a summary CRC and no data-section CRC. With the
same compression the files are the same byte for byte (tests/bag/test_mcap_file.py); the
library's reader reads them back (bag/reader.py).
"""

from __future__ import annotations

import struct
import zlib
from typing import BinaryIO

import lz4.frame
import zstandard

from .options import DEFAULT_LEVEL

MAGIC = b"\x89MCAP0\r\n"
HEADER, FOOTER, SCHEMA, CHANNEL, MESSAGE, CHUNK, MESSAGE_INDEX, CHUNK_INDEX = range(1, 9)
ATTACHMENT_INDEX, STATISTICS, METADATA, METADATA_INDEX, SUMMARY_OFFSET, DATA_END = (
    0x0A, 0x0B, 0x0C, 0x0D, 0x0E, 0x0F)

_MESSAGE_HEAD = struct.Struct("<BQHIQQ")  # opcode, length, channel, sequence, log, publish


def _string(s: str) -> bytes:
    b = s.encode()
    return struct.pack("<I", len(b)) + b


def _string_map(d: dict[str, str]) -> bytes:
    body = b"".join(_string(k) + _string(v) for k, v in d.items())
    return struct.pack("<I", len(body)) + body


def _record(opcode: int, body: bytes) -> bytes:
    return struct.pack("<BQ", opcode, len(body)) + body


def compressor(compression: str, level: int = DEFAULT_LEVEL):
    """``bytes-like -> bytes`` for a chunk, or None (no compression); the level is
    checked by BagOptions (bag/options.py: LEVELS)."""
    if compression == "none":
        return None
    if compression == "zstd":
        return zstandard.ZstdCompressor(level=level).compress
    return lambda data: lz4.frame.compress(data, compression_level=level)


class McapFile:
    """Write one MCAP file to an open binary stream (positioned at its start).

    ``register_schema`` / ``register_channel`` return ids from 1; ``add_message`` takes
    serialized data; ``flush`` ends the chunk in progress and flushes the stream; ``finish``
    writes the summary and the closing magic (it does not close the stream). A stream error
    (OSError) propagates; what was written before it stays as it was.
    """

    def __init__(self, stream: BinaryIO, chunk_size: int, compression: str = "zstd",
                 level: int = DEFAULT_LEVEL) -> None:
        self._fh = stream
        self._chunk_size = chunk_size
        self._compression = "" if compression == "none" else compression
        self._compress = compressor(compression, level)
        self._schemas: list[bytes] = []
        self._channels: list[bytes] = []
        self._chunk_indexes: list[bytes] = []
        self._metadata_indexes: list[bytes] = []
        self._counts: dict[int, int] = {}   # messages per channel, in order of the first
        self._start = self._end = 0
        self._metadata = 0
        self._chunks = 0
        self._new_chunk()

    # -- the chunk in progress ------------------------------------------------------------
    def _new_chunk(self) -> None:
        self._chunk = bytearray()
        self._chunk_messages = 0
        self._chunk_start = self._chunk_end = 0
        self._index: dict[int, list[int]] = {}  # channel -> [log time, offset, ...]

    def _finish_chunk(self) -> None:
        if self._chunk_messages == 0:
            return
        # the file's span from its chunks' (every message is in one)
        first = self._chunks == 0
        self._chunks += 1
        self._start = self._chunk_start if first else min(self._start, self._chunk_start)
        self._end = max(self._end, self._chunk_end)
        data = self._chunk
        crc = zlib.crc32(data)
        packed = data if self._compress is None else self._compress(data)
        head = (struct.pack("<QQQI", self._chunk_start, self._chunk_end, len(data), crc)
                + _string(self._compression) + struct.pack("<Q", len(packed)))
        offset = self._fh.tell()
        self._fh.write(struct.pack("<BQ", CHUNK, len(head) + len(packed)) + head)
        self._fh.write(packed)
        indexes = bytearray()
        at = self._fh.tell()
        offsets = []
        for channel, entries in self._index.items():
            offsets.append(struct.pack("<HQ", channel, at + len(indexes)))
            body = struct.pack("<HI", channel, 8 * len(entries)) + struct.pack(
                f"<{len(entries)}Q", *entries)
            indexes += _record(MESSAGE_INDEX, body)
        self._fh.write(indexes)
        self._chunk_indexes.append(_record(CHUNK_INDEX, (
            struct.pack("<QQQQ", self._chunk_start, self._chunk_end, offset,
                        9 + len(head) + len(packed))
            + struct.pack("<I", 10 * len(offsets)) + b"".join(offsets)
            + struct.pack("<Q", len(indexes)) + _string(self._compression)
            + struct.pack("<QQ", len(packed), len(data)))))
        self._new_chunk()

    def _into_chunk(self, record: bytes) -> None:
        self._chunk += record
        if len(self._chunk) > self._chunk_size:
            self._finish_chunk()

    # -- records --------------------------------------------------------------------------
    def start(self, profile: str, library: str) -> None:
        self._fh.write(MAGIC + _record(HEADER, _string(profile) + _string(library)))

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        sid = len(self._schemas) + 1
        rec = _record(SCHEMA, struct.pack("<H", sid) + _string(name) + _string(encoding)
                      + struct.pack("<I", len(data)) + data)
        self._schemas.append(rec)
        self._into_chunk(rec)
        return sid

    def register_channel(self, topic: str, message_encoding: str, schema_id: int,
                         metadata: dict[str, str]) -> int:
        cid = len(self._channels) + 1
        rec = _record(CHANNEL, struct.pack("<HH", cid, schema_id) + _string(topic)
                      + _string(message_encoding) + _string_map(metadata))
        self._channels.append(rec)
        self._into_chunk(rec)
        return cid

    def add_message(self, channel_id: int, log_time: int, data, publish_time: int,
                    sequence: int = 0) -> None:
        self._counts[channel_id] = self._counts.get(channel_id, 0) + 1
        if self._chunk_messages == 0:
            self._chunk_start = log_time
        elif log_time < self._chunk_start:
            self._chunk_start = log_time
        if log_time > self._chunk_end:
            self._chunk_end = log_time
        self._index.setdefault(channel_id, []).extend((log_time, len(self._chunk)))
        self._chunk_messages += 1
        self._chunk += _MESSAGE_HEAD.pack(MESSAGE, 22 + len(data), channel_id, sequence,
                                          log_time, publish_time)
        self._into_chunk(data)

    def add_metadata(self, name: str, metadata: dict[str, str]) -> None:
        """A Metadata record, written at once (between chunks, as the library does)."""
        rec = _record(METADATA, _string(name) + _string_map(metadata))
        offset = self._fh.tell()
        self._fh.write(rec)
        self._metadata += 1
        self._metadata_indexes.append(_record(METADATA_INDEX, struct.pack(
            "<QQ", offset, len(rec)) + _string(name)))

    def flush(self) -> None:
        self._finish_chunk()
        self._fh.flush()

    def flush_definitions(self) -> None:
        """Everything registered so far onto the stream now: with no message waiting, the
        schema and channel records of the chunk in progress go out as they are, outside a
        chunk (MCAP allows them anywhere in the data section; the summary lists them
        again); with messages, the chunk is finished. Then the stream is flushed. A file
        cut short after this still names its topics (issue 29)."""
        if self._chunk_messages == 0:
            if self._chunk:
                self._fh.write(self._chunk)
                self._chunk = bytearray()
        else:
            self._finish_chunk()
        self._fh.flush()

    def finish(self) -> None:
        self._finish_chunk()
        self._fh.write(_record(DATA_END, struct.pack("<I", 0)))
        start = self._fh.tell()
        summary = bytearray()
        offsets = []
        stats = _record(STATISTICS, struct.pack(
            "<QHIIIIQQ", sum(self._counts.values()), len(self._schemas), len(self._channels), 0,
            self._metadata, self._chunks, self._start, self._end)
            + struct.pack("<I", 10 * len(self._counts))
            + b"".join(struct.pack("<HQ", c, n) for c, n in self._counts.items()))
        for opcode, group in ((SCHEMA, self._schemas), (CHANNEL, self._channels),
                              (STATISTICS, [stats]), (CHUNK_INDEX, self._chunk_indexes),
                              (ATTACHMENT_INDEX, []), (METADATA_INDEX, self._metadata_indexes)):
            at = len(summary)
            for rec in group:
                summary += rec
            offsets.append(_record(SUMMARY_OFFSET, struct.pack(
                "<BQQ", opcode, start + at, len(summary) - at)))
        offset_start = start + len(summary)
        for rec in offsets:
            summary += rec
        footer_head = struct.pack("<BQQQ", FOOTER, 20, start, offset_start)
        crc = zlib.crc32(footer_head, zlib.crc32(summary))
        self._fh.write(summary)
        self._fh.write(footer_head + struct.pack("<I", crc) + MAGIC)
