"""Read a bag's messages back, file after file, in the order they were written."""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import yaml
from mcap.reader import make_reader

from ..errors import BagError


def bag_metadata(bag: str | Path) -> dict:
    """``rosbag2_bagfile_information`` of a bag, or a clear error."""
    bag = Path(bag)
    path = bag / "metadata.yaml"
    if not path.is_file():
        raise BagError(f"{bag} is not a bag (no metadata.yaml); "
                              f"after a crash run `bearing-sim bag reindex {bag}`")
    return yaml.safe_load(path.read_text())["rosbag2_bagfile_information"]


def iter_messages(bag: str | Path, topics: list[str] | None = None
                  ) -> Iterator[tuple[str, object]]:
    """(topic, mcap Message) of every message of the bag's files, in file order."""
    bag = Path(bag)
    for name in bag_metadata(bag)["relative_file_paths"]:
        with open(bag / name, "rb") as fh:
            for _, channel, msg in make_reader(fh).iter_messages(topics=topics):
                yield channel.topic, msg
