"""Rebuild a bag's metadata.yaml from its MCAP files, repairing truncated files first.

    bearing-sim bag reindex bags/default_20261213_170505

A recorder killed hard leaves its last MCAP file without a summary and with a partial
chunk at the end. Such a file is read record by record up to its last complete
chunk and rewritten as a complete MCAP (the damaged original is kept as
``*.mcap.truncated``); then metadata.yaml is rebuilt from every file's statistics. A file
left empty (or holding part of the magic alone) by a kill before its head was written is
rewritten as an MCAP file of no message, with a message saying what was lost; a file
that is not MCAP is refused.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

from ..errors import BagError, WriteError
from .mcap_file import McapFile
from .options import BagOptions
from .qos import from_dicts
from .writer import EARLY_METADATA, TopicInfo, build_metadata, write_metadata

_INDEX = re.compile(r"_(\d+)\.mcap$")


def _files(bag: Path) -> list[Path]:
    files = [p for p in bag.glob("*.mcap") if _INDEX.search(p.name)]
    return sorted(files, key=lambda p: int(_INDEX.search(p.name).group(1)))


def _summary(path: Path):
    try:
        with open(path, "rb") as fh:
            return make_reader(fh).get_summary()
    except (McapError, OSError, ValueError, EOFError):
        return None


#: the first bytes of every MCAP file
MAGIC = b"\x89MCAP0\r\n"


def _check_mcap(path: Path) -> bool:
    """True: an MCAP file (complete or cut short); False: a file left empty (or with part
    of the magic alone) by a writer killed before its head reached the disk. Anything else
    is refused."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(len(MAGIC))
    except OSError as e:
        raise BagError(f"cannot read {path}: {e.strerror}") from None
    if head == MAGIC:
        return True
    if MAGIC.startswith(head):
        return False
    raise BagError(f"{path} is not an MCAP file (it starts with {head[:8]!r}, not the MCAP "
                   "magic): nothing to repair; move it out of the bag")


def repair(path: Path) -> int:
    """Rewrite a truncated MCAP from its complete records; returns the messages kept. On a
    write error (a full disk) nothing is changed: the partial copy is removed."""
    fixed = path.with_suffix(".mcap.repairing")
    try:
        return _repair(path, fixed)
    except OSError as e:
        fixed.unlink(missing_ok=True)
        raise WriteError(f"repairing {path} failed: {e.strerror}; the file is unchanged "
                         "(free some space and run `bearing-sim bag reindex` again)") from None


def _repair(path: Path, fixed: Path) -> int:
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    metadata: list[Metadata] = []
    messages: list[Message] = []
    with open(path, "rb") as fh:
        reader = StreamReader(fh, skip_magic=False)
        try:
            for rec in reader.records:
                if isinstance(rec, Schema):
                    schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    channels[rec.id] = rec
                elif isinstance(rec, Message):
                    messages.append(rec)
                elif isinstance(rec, Metadata):
                    metadata.append(rec)
        except Exception:  # noqa: BLE001 - the truncated tail ends the readable part
            pass
    with open(fixed, "wb") as out:
        w = McapFile(out, BagOptions().chunk_size)
        w.start(profile="ros2", library="bearing_sim_ros (repaired)")
        schema_ids = {sid: w.register_schema(s.name, s.encoding, s.data)
                      for sid, s in schemas.items()}
        channel_ids = {cid: w.register_channel(c.topic, c.message_encoding,
                                               schema_ids.get(c.schema_id, 0), c.metadata)
                       for cid, c in channels.items()}
        kept = 0
        for m in messages:
            if m.channel_id in channel_ids:
                w.add_message(channel_ids[m.channel_id], m.log_time, m.data, m.publish_time,
                              m.sequence)
                kept += 1
        for md in metadata:
            w.add_metadata(md.name, md.metadata)
        w.finish()
    path.rename(path.with_suffix(".mcap.truncated"))
    fixed.rename(path)
    return kept


def _recorded_custom_data(path: Path) -> dict[str, str]:
    """custom_data of the rosbag2 metadata record a file carries at its end, else of the
    record the writer puts at its start (a file cut short has only that one)."""
    found: dict[str, dict[str, str]] = {}
    try:
        with open(path, "rb") as fh:
            for rec in make_reader(fh).iter_metadata():
                if rec.name == "rosbag2":
                    inner = yaml.safe_load(rec.metadata.get("serialized_metadata", "")) or {}
                    found["rosbag2"] = {str(k): str(v)
                                        for k, v in (inner.get("custom_data") or {}).items()}
                elif rec.name == EARLY_METADATA:
                    found["early"] = {str(k): str(v) for k, v in rec.metadata.items()}
    except (McapError, OSError, ValueError, EOFError):
        pass
    return found.get("rosbag2", found.get("early", {}))


def _finish_interrupted(bag: Path, log) -> None:
    """A reindex killed while it rewrote a file leaves ``X.mcap.repairing``: written in
    full and renamed last, so with ``X.mcap`` gone (the original already moved to
    ``X.mcap.truncated``) it is the result and takes the name; with ``X.mcap`` still there
    it may be partial and is removed (the original is untouched and repaired again)."""
    for part in sorted(bag.glob("*.mcap.repairing")):
        target = part.with_suffix("")  # X.mcap
        if target.exists() or not target.with_suffix(".mcap.truncated").exists():
            part.unlink()
            log(f"{part.name}: left by an interrupted reindex before it was complete; "
                "removed (the original is unchanged)")
        else:
            part.rename(target)
            log(f"{target.name}: its repair was complete when an earlier reindex stopped; "
                f"kept (the original is {target.with_suffix('.mcap.truncated').name})")


def reindex(bag: str | Path, log=print) -> dict:
    """Repair what needs it and write metadata.yaml; returns the metadata. Safe to run
    again, on a bag that needs nothing, or after a reindex that was itself killed."""
    bag = Path(bag)
    if not bag.is_dir():
        raise BagError(f"{bag} is not a bag directory")
    _finish_interrupted(bag, log)
    files = _files(bag)
    if not files:
        raise BagError(f"{bag} holds no <name>_<n>.mcap file")
    empty = [path for path in files if not _check_mcap(path)]
    topics: dict[str, TopicInfo] = {}
    counts: dict[str, int] = {}
    stats = []
    compression = "unknown"
    custom: dict[str, str] = {}
    for path in files:
        if path in empty:  # repair reads no record from it and writes an empty file
            repair(path)
            ends = [(name, end) for name, _, end, _ in stats if end is not None]
            starts = [start for _, start, _, _ in stats if start is not None]
            since = (f"after the first {(ends[-1][1] - starts[0]) * 1e-9:.3f} s of the "
                     f"recording (the end of {ends[-1][0]})" if ends and starts else
                     "from the start of the recording")
            log(f"{path.name}: empty: its writer was killed before the file's head reached "
                f"the disk, so nothing it received for this file was kept (lost: all it "
                f"recorded {since}, up to the kill); rewrote it as an MCAP file of no "
                f"message (original kept as {path.with_suffix('.mcap.truncated').name})")
        summary = _summary(path)
        if summary is None or summary.statistics is None:
            kept = repair(path)
            log(f"{path.name}: truncated; rewrote its {kept} complete messages "
                f"(original kept as {path.with_suffix('.mcap.truncated').name})")
            summary = _summary(path)
        st = summary.statistics
        for cid, ch in summary.channels.items():
            schema = summary.schemas.get(ch.schema_id)
            qos = from_dicts(yaml.safe_load(ch.metadata.get("offered_qos_profiles", "[]")) or [])
            topics.setdefault(ch.topic, TopicInfo(ch.topic, schema.name if schema else "",
                                                  tuple(qos), ch.metadata.get("topic_type_hash",
                                                                              "")))
            counts[ch.topic] = counts.get(ch.topic, 0) + st.channel_message_counts.get(cid, 0)
        for ci in summary.chunk_indexes[:1]:
            compression = ci.compression or "none"
        custom.update(_recorded_custom_data(path))
        n = st.message_count
        stats.append((path.name, st.message_start_time if n else None,
                      st.message_end_time if n else None, n))
    custom.pop("mcap_chunk_compression", None)
    meta = build_metadata([(t, counts.get(name, 0)) for name, t in topics.items()], stats,
                          compression, {**custom, "reindexed": "true"})
    write_metadata(bag, meta)
    return meta
