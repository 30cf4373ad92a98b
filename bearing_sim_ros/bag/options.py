"""Options of a bag (compression, chunking, splitting), without importing the writer."""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import BagError

#: MCAP chunk compressions
COMPRESSIONS = ("zstd", "lz4", "none")
#: chunk compression level by default: zstd 1, the MCAP C++ writer's CompressionLevel::Default
#: (what rosbag2's MCAP storage writes; the Python ``mcap`` library's Writer uses zstd's 3);
#: for lz4 frame, levels below 3 are its fast mode, the same bytes as its default
DEFAULT_LEVEL = 1
#: accepted levels: zstd from the C++ writer's Fastest (-5) to zstd's maximum (22), lz4
#: frame 0 to 16 (lz4.frame.COMPRESSIONLEVEL_MAX); none takes any and ignores it
LEVELS = {"zstd": (-5, 22), "lz4": (0, 16)}


@dataclass
class BagOptions:
    compression: str = "zstd"
    compression_level: int = DEFAULT_LEVEL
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
        if self.compression in LEVELS:
            lo, hi = LEVELS[self.compression]
            if not (isinstance(self.compression_level, int) and
                    lo <= self.compression_level <= hi):
                raise BagError(f"compression level {self.compression_level} is outside "
                               f"{lo}..{hi} for {self.compression}")
        if self.chunk_size < 1024:
            raise BagError(f"chunk size {self.chunk_size} B is below 1024 B")
        if not (self.split_size >= 0 and self.split_duration >= 0 and self.flush_interval >= 0):
            raise BagError("split size, split duration and flush interval must be >= 0")
        if 0 < self.split_size < 1024 * 1024:
            raise BagError(f"split size {self.split_size} B is below 1 MiB")
