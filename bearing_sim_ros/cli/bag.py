"""``bearing-sim bag reindex``: repair truncated MCAP files and rebuild metadata.yaml."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(sub) -> None:
    p = sub.add_parser("bag", help="bag tools")
    bag_sub = p.add_subparsers(dest="bag_command", required=True)
    rei = bag_sub.add_parser("reindex", help="repair truncated MCAP files and rebuild "
                                             "metadata.yaml (after a crash)")
    rei.add_argument("bag", help="bag directory")
    rei.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from ..bag.reindex import reindex

    meta = reindex(args.bag)["rosbag2_bagfile_information"]
    print(f"{args.bag}: {meta['message_count']} messages, "
          f"{meta['duration']['nanoseconds'] * 1e-9:.3f} s, files "
          f"{', '.join(meta['relative_file_paths'])}")
    for t in meta["topics_with_message_count"]:
        print(f"  {t['topic_metadata']['name']:32s} {t['topic_metadata']['type']:30s} "
              f"{t['message_count']}")
    print(f"  rebuilt {Path(args.bag) / 'metadata.yaml'}")
    return 0
