"""Options of a bag (compression, chunking, splitting), without importing the writer."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import BagError

#: MCAP chunk compressions
COMPRESSIONS = ("zstd", "lz4", "none")


@dataclass
class BagOptions:
    compression: str = "zstd"
    chunk_size: int = 4 * 1024 * 1024
    split_size: int = 0          # bytes per file, 0: no split
    split_duration: float = 0.0  # seconds per file, 0: no split
    #: seconds of log time after which the chunk in progress is written out (0: only when
    #: full): what a kill -9 or a power cut can lose at most
    flush_interval: float = 1.0
    fsync: bool = True           # fsync after each flush (a power cut keeps it too)
    custom_data: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.compression not in COMPRESSIONS:
            raise BagError(f"compression '{self.compression}' is not one of "
                           f"{', '.join(COMPRESSIONS)}")
        if self.chunk_size < 1024:
            raise BagError(f"chunk size {self.chunk_size} B is below 1024 B")
        if not (self.split_size >= 0 and self.split_duration >= 0 and self.flush_interval >= 0):
            raise BagError("split size, split duration and flush interval must be >= 0")
        if 0 < self.split_size < 1024 * 1024:
            raise BagError(f"split size {self.split_size} B is below 1 MiB")
