//! An occupancy grid rendered from scans at their (optimised) poses (SPEC §5's
//! global map as a raster): each beam's cells are traced from the sensor to the
//! return (Bresenham); cells along the beam gain evidence of free space, the cell of
//! the return of occupancy, in log-odds (Thrun et al. 2005, ch. 9). Cell values follow
//! ROS `nav_msgs/OccupancyGrid`: −1 unknown, 0–100 the probability of occupancy.
use crate::options::{OptionsError, positive};
use glm_extract::Scan;
use glm_fit::Pose2;

/// Options of [`OccupancyGrid::render`].
///
/// ```
/// assert_eq!(glm_slam::GridOptions::default().resolution, 0.05);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridOptions {
    /// Cell size (metres). Default 0.05 m.
    pub resolution: f64,
    /// Returns farther than this are not traced (metres). Default 20 m.
    pub max_range: f64,
    /// Log-odds added to the return's cell. Default 0.85 (p = 0.7).
    pub hit: f64,
    /// Log-odds added to each traversed cell (negative). Default −0.4 (p = 0.4).
    pub miss: f64,
    /// Margin around the drawn extent (metres). Default 1 m.
    pub margin: f64,
}

impl Default for GridOptions {
    fn default() -> Self {
        GridOptions {
            resolution: 0.05,
            max_range: 20.0,
            hit: 0.85,
            miss: -0.4,
            margin: 1.0,
        }
    }
}

impl GridOptions {
    /// Checks `resolution`, `max_range` and `hit` positive, `miss` negative and
    /// finite, `margin` non-negative.
    ///
    /// ```
    /// let o = glm_slam::GridOptions { resolution: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "resolution");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive("resolution", self.resolution)?;
        positive("max_range", self.max_range)?;
        positive("hit", self.hit)?;
        if !(self.miss.is_finite() && self.miss < 0.0) {
            return Err(OptionsError::new("miss", "must be finite and negative"));
        }
        crate::options::non_negative("margin", self.margin)
    }
}

/// A 2-D occupancy grid, row-major from the lower-left cell (ROS convention).
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Cell size (metres).
    pub resolution: f64,
    /// World coordinates of the lower-left corner of cell (0, 0).
    pub origin: (f64, f64),
    /// −1 unknown, else 0–100 (probability of occupancy in percent).
    pub cells: Vec<i8>,
}

/// The most cells a grid may have (bounded memory: 400 M cells at 1 byte).
const MAX_CELLS: usize = 400_000_000;

impl OccupancyGrid {
    /// Renders `scans` at their `world_from_scan` poses; `None` when there is no
    /// finite return or the extent would exceed 4 · 10⁸ cells.
    ///
    /// ```
    /// use glm_extract::Scan;
    /// use glm_fit::{Point2, Pose2};
    /// use glm_slam::{GridOptions, OccupancyGrid};
    /// let wall: Vec<Point2> = (0..41).map(|i| Point2::new(2.0, -1.0 + 0.05 * i as f64)).collect();
    /// let scan = Scan::from_points(&wall).unwrap();
    /// let g = OccupancyGrid::render(&[(Pose2::identity(), &scan)], &GridOptions::default()).unwrap();
    /// assert!(g.get(2.01, 0.0).unwrap() > 50); // the wall
    /// assert!((0..50).contains(&g.get(1.0, 0.0).unwrap())); // free space before it
    /// assert_eq!(g.get(2.8, 0.0), Some(-1)); // unknown behind it
    /// ```
    pub fn render(scans: &[(Pose2, &Scan)], opts: &GridOptions) -> Option<OccupancyGrid> {
        let res = opts.resolution;
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for &(pose, scan) in scans {
            if !pose.is_finite() {
                continue;
            }
            for (_, p) in scan.valid_points() {
                if p.x.hypot(p.y) > opts.max_range {
                    continue;
                }
                let w = pose * p;
                x0 = x0.min(w.x);
                y0 = y0.min(w.y);
                x1 = x1.max(w.x);
                y1 = y1.max(w.y);
            }
            x0 = x0.min(pose.x());
            y0 = y0.min(pose.y());
            x1 = x1.max(pose.x());
            y1 = y1.max(pose.y());
        }
        if !(x0.is_finite() && y1.is_finite()) {
            return None;
        }
        let (ox, oy) = (x0 - opts.margin, y0 - opts.margin);
        let width = ((x1 + opts.margin - ox) / res).ceil() as usize + 1;
        let height = ((y1 + opts.margin - oy) / res).ceil() as usize + 1;
        if width.checked_mul(height)? > MAX_CELLS {
            return None;
        }
        let mut logodds = vec![0f32; width * height];
        let mut seen = vec![false; width * height];
        let cell = |x: f64, y: f64| {
            (
                ((x - ox) / res).floor() as i64,
                ((y - oy) / res).floor() as i64,
            )
        };
        let (hit, miss) = (opts.hit as f32, opts.miss as f32);
        for &(pose, scan) in scans {
            if !pose.is_finite() {
                continue;
            }
            let (sx, sy) = cell(pose.x(), pose.y());
            for (_, p) in scan.valid_points() {
                if p.x.hypot(p.y) > opts.max_range {
                    continue;
                }
                let w = pose * p;
                let (ex, ey) = cell(w.x, w.y);
                // Bresenham from the sensor's cell to the return's (exclusive).
                let (dx, dy) = ((ex - sx).abs(), -(ey - sy).abs());
                let (stx, sty) = ((ex - sx).signum(), (ey - sy).signum());
                let (mut x, mut y, mut err) = (sx, sy, dx + dy);
                while (x, y) != (ex, ey) {
                    let k = y as usize * width + x as usize;
                    logodds[k] += miss;
                    seen[k] = true;
                    let e2 = 2 * err;
                    if e2 >= dy {
                        err += dy;
                        x += stx;
                    }
                    if e2 <= dx {
                        err += dx;
                        y += sty;
                    }
                }
                let k = ey as usize * width + ex as usize;
                // A cell the beam ends in counts once per beam as a hit.
                logodds[k] += hit;
                seen[k] = true;
            }
        }
        let cells = logodds
            .iter()
            .zip(&seen)
            .map(|(&l, &s)| {
                if s {
                    (100.0 / (1.0 + (-l as f64).exp())).round() as i8
                } else {
                    -1
                }
            })
            .collect();
        Some(OccupancyGrid {
            width,
            height,
            resolution: res,
            origin: (ox, oy),
            cells,
        })
    }

    /// The value of the cell holding world point `(x, y)`, if inside.
    pub fn get(&self, x: f64, y: f64) -> Option<i8> {
        let cx = ((x - self.origin.0) / self.resolution).floor();
        let cy = ((y - self.origin.1) / self.resolution).floor();
        if cx < 0.0 || cy < 0.0 || cx >= self.width as f64 || cy >= self.height as f64 {
            return None;
        }
        Some(self.cells[cy as usize * self.width + cx as usize])
    }
}
