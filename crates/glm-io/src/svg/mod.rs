//! SVG output. [`SvgDoc`] is the one SVG writer of the workspace (a small document
//! builder used by glm-sim's and glm-eval's figures too); [`SvgFigure`] draws scans
//! and maps with it. Figure coordinates are metres in whatever frame the caller names
//! (the sensor frame for [`scan_svg`], the world frame for [`map_svg`]); the figure is
//! scaled to [`SvgStyle::width_px`] with y pointing up and a 1 m scale bar.
use crate::atomic::write_atomic;
use crate::error::{OptionError, WriteError};
use glm_extract::{LineMap, Scan};
use glm_fit::{Point2, Pose2};
use std::path::Path;

mod doc;

pub use doc::{Frame, SvgAttrs, SvgDoc, escape as svg_escape};

/// Drawing options (sizes in pixels of the output image).
///
/// ```
/// let s = glm_io::SvgStyle::default();
/// assert_eq!(s.width_px, 800.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SvgStyle {
    /// Image width, px. Default 800.
    pub width_px: f64,
    /// Blank border, px. Default 20.
    pub margin_px: f64,
    /// Radius of a point, px. Default 1.6.
    pub point_radius_px: f64,
    /// Width of a line segment, px. Default 2.5.
    pub line_width_px: f64,
    /// Size of a pose marker, px. Default 12.
    pub pose_size_px: f64,
    /// Background colour. Default `"white"`.
    pub background: String,
}

impl SvgStyle {
    /// Checks every size is finite and ≥ 0 (the width > 0); the error names the field.
    ///
    /// ```
    /// let s = glm_io::SvgStyle { width_px: 0.0, ..Default::default() };
    /// assert_eq!(s.validate().unwrap_err().field, "width_px");
    /// ```
    pub fn validate(&self) -> Result<(), OptionError> {
        if !(self.width_px.is_finite() && self.width_px > 0.0) {
            return Err(OptionError {
                field: "width_px",
                reason: "must be finite and > 0",
            });
        }
        for (field, v) in [
            ("margin_px", self.margin_px),
            ("point_radius_px", self.point_radius_px),
            ("line_width_px", self.line_width_px),
            ("pose_size_px", self.pose_size_px),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(OptionError {
                    field,
                    reason: "must be finite and >= 0",
                });
            }
        }
        Ok(())
    }
}

impl Default for SvgStyle {
    fn default() -> Self {
        SvgStyle {
            width_px: 800.0,
            margin_px: 20.0,
            point_radius_px: 1.6,
            line_width_px: 2.5,
            pose_size_px: 12.0,
            background: "white".into(),
        }
    }
}

/// A colour per line, cycled.
///
/// ```
/// assert_eq!(glm_io::PALETTE.len(), 8);
/// ```
pub const PALETTE: [&str; 8] = [
    "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2", "#bcbd22",
];

enum Item {
    Points {
        pts: Vec<Point2>,
        color: String,
        radius: f64,
    },
    Segments {
        segs: Vec<(Point2, Point2)>,
        color: Option<String>,
        width: f64,
    },
    Polyline {
        pts: Vec<Point2>,
        color: String,
        width: f64,
    },
    Pose {
        pose: Pose2,
        color: String,
    },
}

/// A figure under construction: layers drawn in the order they are added
/// ([`Default`]: an empty figure with the default style).
///
/// ```
/// use glm_fit::{Point2, Pose2};
/// let mut fig = glm_io::SvgFigure::new(glm_io::SvgStyle::default()).unwrap();
/// fig.points([Point2::new(0.0, 0.0), Point2::new(2.0, 1.0)], "#444")
///     .segments([(Point2::new(0.0, 0.0), Point2::new(2.0, 0.0))], Some("#1f77b4"))
///     .pose(Pose2::new(1.0, 0.5, 0.3), "#d62728");
/// let svg = fig.render();
/// assert!(svg.starts_with("<svg") && svg.contains("<line") && svg.contains("<polygon"));
/// ```
#[derive(Default)]
pub struct SvgFigure {
    style: SvgStyle,
    items: Vec<Item>,
    title: Option<String>,
}

fn finite(p: &Point2) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

impl SvgFigure {
    /// An empty figure; fails when the style is invalid ([`SvgStyle::validate`]).
    pub fn new(style: SvgStyle) -> Result<SvgFigure, OptionError> {
        style.validate()?;
        Ok(SvgFigure {
            style,
            items: Vec::new(),
            title: None,
        })
    }

    /// Sets a caption drawn at the top left.
    pub fn title(&mut self, text: &str) -> &mut Self {
        self.title = Some(text.to_string());
        self
    }

    /// Adds points (non-finite ones are skipped).
    pub fn points(&mut self, pts: impl IntoIterator<Item = Point2>, color: &str) -> &mut Self {
        let pts = pts.into_iter().filter(finite).collect();
        self.items.push(Item::Points {
            pts,
            color: color.into(),
            radius: self.style.point_radius_px,
        });
        self
    }

    /// Adds line segments; with `color` `None` each gets the next [`PALETTE`] colour.
    pub fn segments(
        &mut self,
        segs: impl IntoIterator<Item = (Point2, Point2)>,
        color: Option<&str>,
    ) -> &mut Self {
        let segs = segs
            .into_iter()
            .filter(|(a, b)| finite(a) && finite(b))
            .collect();
        self.items.push(Item::Segments {
            segs,
            color: color.map(str::to_string),
            width: self.style.line_width_px,
        });
        self
    }

    /// Adds a trajectory: a polyline through the poses' positions.
    pub fn trajectory(&mut self, poses: &[Pose2], color: &str) -> &mut Self {
        let pts = poses
            .iter()
            .filter(|p| p.is_finite())
            .map(|p| Point2::new(p.x(), p.y()))
            .collect();
        self.items.push(Item::Polyline {
            pts,
            color: color.into(),
            width: 0.6 * self.style.line_width_px,
        });
        self
    }

    /// Adds a pose marker: a triangle pointing along the pose's x axis.
    pub fn pose(&mut self, pose: Pose2, color: &str) -> &mut Self {
        if pose.is_finite() {
            self.items.push(Item::Pose {
                pose,
                color: color.into(),
            });
        }
        self
    }

    fn bounds(&self) -> (f64, f64, f64, f64) {
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        let mut add = |p: &Point2| {
            x0 = x0.min(p.x);
            y0 = y0.min(p.y);
            x1 = x1.max(p.x);
            y1 = y1.max(p.y);
        };
        for it in &self.items {
            match it {
                Item::Points { pts, .. } | Item::Polyline { pts, .. } => {
                    pts.iter().for_each(&mut add)
                }
                Item::Segments { segs, .. } => segs.iter().for_each(|(a, b)| {
                    add(a);
                    add(b)
                }),
                Item::Pose { pose, .. } => add(&Point2::new(pose.x(), pose.y())),
            }
        }
        if !x0.is_finite() {
            return (-1.0, -1.0, 1.0, 1.0);
        }
        // At least 1 m of extent in each direction.
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let (hw, hh) = ((0.5 * (x1 - x0)).max(0.5), (0.5 * (y1 - y0)).max(0.5));
        (cx - hw, cy - hh, cx + hw, cy + hh)
    }

    /// The SVG document.
    pub fn render(&self) -> String {
        let st = &self.style;
        let (x0, y0, x1, y1) = self.bounds();
        let inner = (st.width_px - 2.0 * st.margin_px).max(10.0);
        let scale = inner / (x1 - x0);
        // Room for the caption above the drawing.
        let top = st.margin_px + if self.title.is_some() { 18.0 } else { 0.0 };
        let height = (y1 - y0) * scale + top + st.margin_px;
        let frame = Frame {
            x0,
            y1,
            scale,
            left: st.margin_px,
            top,
        };
        let px = |p: &Point2| frame.px(*p);
        let mut doc = SvgDoc::new(st.width_px, height, SvgAttrs::new());
        doc.background(&st.background);
        let mut palette = PALETTE.iter().cycle();
        for it in &self.items {
            match it {
                Item::Points { pts, color, radius } => {
                    if !pts.is_empty() {
                        doc.dots(pts.iter().map(px), 2.0 * radius, color);
                    }
                }
                Item::Segments { segs, color, width } => {
                    for (a, b) in segs {
                        let c = color
                            .as_deref()
                            .unwrap_or_else(|| palette.next().copied().unwrap_or("black"));
                        let attrs = SvgAttrs::new().stroke(c).stroke_width(*width).round_caps();
                        doc.line(px(a), px(b), &attrs);
                    }
                }
                Item::Polyline { pts, color, width } => {
                    if pts.len() >= 2 {
                        let attrs = SvgAttrs::new()
                            .fill("none")
                            .stroke(color)
                            .stroke_width(*width);
                        doc.polyline(pts.iter().map(px), &attrs);
                    }
                }
                Item::Pose { pose, color } => {
                    let (cx, cy) = px(&Point2::new(pose.x(), pose.y()));
                    let k = st.pose_size_px;
                    // Screen y points down: a world angle θ is −θ on screen.
                    let (sn, cs) = (-pose.theta()).sin_cos();
                    let corner = |u: f64, v: f64| (cx + cs * u - sn * v, cy + sn * u + cs * v);
                    let corners = [
                        corner(k, 0.0),
                        corner(-0.5 * k, 0.5 * k),
                        corner(-0.5 * k, -0.5 * k),
                    ];
                    let attrs = SvgAttrs::new().fill(color).attr("fill-opacity", 0.8);
                    doc.polygon(corners, &attrs);
                }
            }
        }
        // 1 m scale bar, bottom left.
        let (bx, by) = (st.margin_px, height - 0.5 * st.margin_px);
        doc.line(
            (bx, by),
            (bx + scale, by),
            &SvgAttrs::new().stroke("black").stroke_width(2.0),
        );
        let font = SvgAttrs::new().attr("font-family", "sans-serif");
        doc.text(
            (bx + scale + 4.0, by + 4.0),
            "1 m",
            &font.clone().font_size(11.0),
        );
        if let Some(t) = &self.title {
            doc.text((st.margin_px, st.margin_px), t, &font.font_size(13.0));
        }
        doc.finish()
    }

    /// Writes the figure atomically.
    pub fn write(&self, path: &Path) -> Result<(), WriteError> {
        let text = self.render();
        write_atomic(path, |f| std::io::Write::write_all(f, text.as_bytes()))
    }
}

/// A figure of one scan in the sensor frame: points supporting a line (grey), the
/// lines' segments (one colour each), unassociated points (red), the sensor (a
/// triangle at the origin pointing along x).
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::Point2;
/// let pts: Vec<_> = (0..10).map(|i| Point2::new(1.0, -0.5 + 0.1 * i as f64)).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut map = LineMap::new();
/// map.push_fitted(&scan, 0..8, 0.01).unwrap();
/// map.finish(&scan);
/// let svg = glm_io::scan_svg(&scan, &map, &Default::default()).unwrap().render();
/// assert_eq!(svg.matches("<line").count(), 2); // one segment + the scale bar
/// ```
pub fn scan_svg(scan: &Scan, map: &LineMap, style: &SvgStyle) -> Result<SvgFigure, OptionError> {
    let mut fig = SvgFigure::new(style.clone())?;
    let unassoc = map.unassociated();
    let supported = scan
        .valid_points()
        .filter(|(i, _)| unassoc.binary_search(i).is_err())
        .map(|(_, p)| p);
    fig.points(supported, "#777777");
    fig.segments(map.segments(), None);
    fig.points(unassoc.iter().map(|&i| scan.point(i)), "#d62728");
    fig.pose(Pose2::identity(), "#000000");
    Ok(fig)
}

/// A figure of a map in the world frame: points (grey), line segments (one colour
/// each), the trajectory (orange polyline) and its last pose.
///
/// ```
/// use glm_fit::{Point2, Pose2};
/// let traj = [Pose2::new(0.0, 0.0, 0.0), Pose2::new(1.0, 0.0, 0.0)];
/// let seg = [(Point2::new(0.0, 1.0), Point2::new(3.0, 1.0))];
/// let svg = glm_io::map_svg(&[Point2::new(0.5, 1.0)], &seg, &traj, &Default::default()).unwrap().render();
/// assert!(svg.contains("<polyline"));
/// ```
pub fn map_svg(
    points: &[Point2],
    segments: &[(Point2, Point2)],
    trajectory: &[Pose2],
    style: &SvgStyle,
) -> Result<SvgFigure, OptionError> {
    let mut fig = SvgFigure::new(style.clone())?;
    fig.points(points.iter().copied(), "#999999");
    fig.segments(segments.iter().copied(), None);
    fig.trajectory(trajectory, "#ff7f0e");
    if let Some(last) = trajectory.last() {
        fig.pose(*last, "#000000");
    }
    Ok(fig)
}
