"""Type stubs of glm_lines (the native module glm_lines._glm_lines)."""

from os import PathLike
from typing import Any, Iterator, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike1 = Union[npt.ArrayLike, Sequence[float]]
PoseLike = Union[npt.ArrayLike, Sequence[float]]
JsonArg = Union[None, str, "PathLike[str]", Mapping[str, Any]]

class Lines:
    """The line map of one scan, one row per line (sensor frame)."""

    method: str
    seed: int
    scan_index: int
    @property
    def radius(self) -> npt.NDArray[np.float64]:
        """r (m): distance of each line from the sensor, shape (N,)."""
    @property
    def angle(self) -> npt.NDArray[np.float64]:
        """α (rad): direction of each line's normal, shape (N,)."""
    @property
    def covariance(self) -> npt.NDArray[np.float64]:
        """Covariance of (r, α) per line, [[var r, cov], [cov, var α]], shape (N, 2, 2)."""
    @property
    def start(self) -> npt.NDArray[np.float64]:
        """First end point (x, y) of each segment, shape (N, 2)."""
    @property
    def end(self) -> npt.NDArray[np.float64]:
        """Last end point (x, y) of each segment, shape (N, 2)."""
    @property
    def n_points(self) -> npt.NDArray[np.int64]:
        """Supporting points per line, shape (N,)."""
    @property
    def line_id(self) -> npt.NDArray[np.int64]:
        """The physical line each entry is a piece of (collinear pieces share it), shape (N,)."""
    @property
    def assignment(self) -> npt.NDArray[np.int64]:
        """The line of each reading, -1 where none, shape (n,)."""
    @property
    def unassociated(self) -> npt.NDArray[np.int64]:
        """Valid readings on no line, increasing."""
    def __len__(self) -> int: ...

class Scan:
    """One laser scan (ROS LaserScan semantics: NaN/±inf readings are invalid)."""

    def __init__(
        self,
        ranges: ArrayLike1,
        angle_min: float,
        angle_increment: float,
        range_min: float = 0.0,
        range_max: float = float("inf"),
        index: int = 0,
    ) -> None: ...
    @property
    def index(self) -> int: ...
    @property
    def ranges(self) -> npt.NDArray[np.float64]: ...
    @property
    def angles(self) -> npt.NDArray[np.float64]: ...
    @property
    def intensities(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def valid(self) -> npt.NDArray[np.bool_]: ...
    @property
    def points(self) -> npt.NDArray[np.float64]:
        """Sensor-frame (x, y) per reading, NaN where invalid, shape (n, 2)."""
    @property
    def angle_min(self) -> float: ...
    @property
    def angle_increment(self) -> float: ...
    @property
    def range_min(self) -> float: ...
    @property
    def range_max(self) -> float: ...
    @property
    def stamp(self) -> Optional[float]: ...
    @property
    def pose(self) -> Optional[npt.NDArray[np.float64]]:
        """World pose [x, y, theta] (the log's, or the simulated truth)."""
    @property
    def odometry(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def frame_id(self) -> Optional[str]: ...
    @property
    def cases(self) -> Optional[str]:
        """Simulated only: 'A' (no return), 'B' (short) or 'C' (normal) per beam."""
    @property
    def hits(self) -> Optional[npt.NDArray[np.int64]]:
        """Simulated only: wall label hit by each beam, -1 for none."""
    @property
    def true_ranges(self) -> Optional[npt.NDArray[np.float64]]:
        """Simulated only: noise-free range per beam, NaN where none."""
    def extract(
        self,
        method: str = "wsac-ge",
        seed: int = 0,
        scan_index: Optional[int] = None,
        **options: Any,
    ) -> Lines:
        """Lines of this scan, as `glm extract --scan <index> --seed <seed>`."""
    def __len__(self) -> int: ...

class LogReader(Iterator[Scan]):
    """Iterator over the scans of a log."""

    format: str
    def __iter__(self) -> "LogReader": ...
    def __next__(self) -> Scan: ...

class Match:
    """Result of match_scans; pose is a_from_b [x, y, theta]."""

    matcher: str
    @property
    def pose(self) -> npt.NDArray[np.float64]: ...
    @property
    def covariance(self) -> npt.NDArray[np.float64]:
        """Covariance of (x, y, theta), shape (3, 3)."""
    @property
    def fitness(self) -> float:
        """Inlier ratio of b's points at the final pose, in [0, 1]."""
    @property
    def residual(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def observability(self) -> float: ...
    @property
    def weak_direction(self) -> Optional[npt.NDArray[np.float64]]: ...

class Simulation:
    """A simulated run: scans with truth, and the world's walls."""

    scans: list[Scan]
    seed: int
    @property
    def walls(self) -> npt.NDArray[np.float64]:
        """Wall end points [x1, y1, x2, y2], shape (m, 4)."""
    @property
    def wall_labels(self) -> npt.NDArray[np.int64]: ...
    def __len__(self) -> int: ...

def extract(
    ranges: ArrayLike1,
    angle_min: float,
    angle_increment: float,
    range_min: float = 0.0,
    range_max: float = float("inf"),
    method: str = "wsac-ge",
    seed: int = 0,
    scan_index: int = 0,
    **options: Any,
) -> Lines:
    """Lines of one scan; `options` set fields of the method's options by name
    (ValueError naming the field when unknown or invalid)."""

def extract_batch(
    ranges: npt.ArrayLike,
    angle_min: float,
    angle_increment: float,
    range_min: float = 0.0,
    range_max: float = float("inf"),
    method: str = "wsac-ge",
    seed: int = 0,
    scan_index: int = 0,
    **options: Any,
) -> list[Lines]:
    """Lines of each row of an (m, n) array; row i is scan `scan_index + i`.
    Runs in parallel without the GIL."""

def read_log(path: Union[str, "PathLike[str]"], topic: Optional[str] = None) -> LogReader:
    """Scans of a log in any format GLM reads (.dat, CARMEN, ROS 2 bag, MCAP, CSV,
    LaserScan JSON, CSM JSON)."""

def match_scans(
    a: Scan,
    b: Scan,
    matcher: str = "glm",
    guess: Optional[PoseLike] = None,
    method: str = "wsac-ge",
    seed: int = 0,
) -> Match:
    """Aligns b to a from `guess` (a_from_b; default: relative odometry, else
    identity)."""

def simulate(
    world: JsonArg = None,
    trajectory: JsonArg = None,
    laser: JsonArg = None,
    seed: int = 7,
) -> Simulation:
    """Runs glm-sim (default: the embedded benchmark)."""

def methods() -> list[str]:
    """Extractor names."""

def options(method: str) -> dict[str, Any]:
    """The default options of `method`: the names `extract(**options)` takes (nested
    structs as dicts; `+clus` methods have a `clus` dict)."""

def matchers() -> list[str]:
    """Matcher names."""
