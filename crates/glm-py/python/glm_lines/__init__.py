"""GLM line maps from 2D laser scans: numpy scans in, lines out.

``extract`` turns one scan (ranges and beam geometry, as in ROS
``sensor_msgs/LaserScan``) into a :class:`Lines` map; ``extract_batch`` does many
scans at once, in parallel and without the GIL. ``read_log`` iterates the scans of
any log GLM reads, ``match_scans`` aligns two scans, and ``simulate`` runs the
benchmark simulator with its ground truth.

Results equal the ``glm`` command line's: ``extract(..., seed=N, scan_index=K)`` on
scan K of a log (or ``scan.extract(seed=N)``) gives the lines of
``glm extract LOG --scan K --seed N``.
"""

from ._glm_lines import (
    Lines,
    LogReader,
    Match,
    Scan,
    Simulation,
    __version__,
    extract,
    extract_batch,
    match_scans,
    matchers,
    methods,
    options,
    read_log,
    simulate,
)

__all__ = [
    "Lines",
    "LogReader",
    "Match",
    "Scan",
    "Simulation",
    "__version__",
    "extract",
    "extract_batch",
    "match_scans",
    "matchers",
    "methods",
    "options",
    "read_log",
    "simulate",
]
