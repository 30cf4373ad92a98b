"""Read a bag's messages back, file after file, in the order they were written."""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Iterator

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader

from ..errors import BagError


def _repair_hint(bag: Path) -> str:
    return f"`bearing-sim bag reindex {bag}` repairs it"


def bag_metadata(bag: str | Path) -> dict:
    """``rosbag2_bagfile_information`` of a bag, or a clear error."""
    bag = Path(bag)
    path = bag / "metadata.yaml"
    if not bag.is_dir():
        raise BagError(f"{bag} is not a bag directory")
    if not path.is_file():
        raise BagError(f"{bag} is not a bag (no metadata.yaml); after a crash "
                       + _repair_hint(bag))
    try:
        info = yaml.safe_load(path.read_text())["rosbag2_bagfile_information"]
        files = info["relative_file_paths"]
        if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
            raise TypeError
    except (yaml.YAMLError, UnicodeDecodeError, KeyError, TypeError):
        raise BagError(f"{path} is damaged (not rosbag2 bag information with "
                       f"relative_file_paths); {_repair_hint(bag)}") from None
    return info


def iter_messages(bag: str | Path, topics: list[str] | None = None
                  ) -> Iterator[tuple[str, object]]:
    """(topic, mcap Message) of every message of the bag's files, in file order. A file that
    is missing, truncated or not MCAP is an error naming it and the repair."""
    bag = Path(bag)
    for name in bag_metadata(bag)["relative_file_paths"]:
        path = bag / name
        try:
            with open(path, "rb") as fh:
                for _, channel, msg in make_reader(fh).iter_messages(topics=topics):
                    yield channel.topic, msg
        except FileNotFoundError:
            raise BagError(f"{path} is listed in metadata.yaml but missing; "
                           + _repair_hint(bag)) from None
        except (McapError, EOFError, ValueError, KeyError, struct.error) as e:
            raise BagError(f"{path} cannot be read ({type(e).__name__}: {e}): truncated or "
                           f"damaged; {_repair_hint(bag)}") from None
