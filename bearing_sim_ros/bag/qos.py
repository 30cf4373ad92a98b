"""QoS profiles as rosbag2 stores them (metadata version 9)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import yaml

#: rmw's "unspecified" duration, which rosbag2 writes for default deadline etc.
INFINITE = {"sec": 9223372036, "nsec": 854775807}


@dataclass(frozen=True)
class Qos:
    history: str = "keep_last"        # keep_last | keep_all
    depth: int = 10
    reliability: str = "reliable"     # reliable | best_effort
    durability: str = "volatile"      # volatile | transient_local

    def with_depth(self, depth: int) -> "Qos":
        return replace(self, depth=depth)

    def as_dict(self) -> dict:
        return {"history": self.history, "depth": self.depth, "reliability": self.reliability,
                "durability": self.durability, "deadline": dict(INFINITE),
                "lifespan": dict(INFINITE), "liveliness": "automatic",
                "liveliness_lease_duration": dict(INFINITE),
                "avoid_ros_namespace_conventions": False}


def profiles_list(profiles: list[Qos]) -> list[dict]:
    return [p.as_dict() for p in profiles]


def profiles_text(profiles: list[Qos]) -> str:
    """The YAML text of the channel metadata ``offered_qos_profiles``."""
    return yaml.safe_dump(profiles_list(profiles), default_flow_style=False,
                          sort_keys=False).strip()


def from_dicts(items: list[dict]) -> list[Qos]:
    return [Qos(d.get("history", "keep_last"), int(d.get("depth", 10)),
                d.get("reliability", "reliable"), d.get("durability", "volatile"))
            for d in items or []]
