//! SVG figures of a world, a trajectory and one scan.
use crate::World;
use glm_fit::{Point2, Pose2};
use std::fmt::Write;

/// What to draw besides the walls, and how. Defaults: 40 px per metre, 0.6 m margin,
/// labels shown.
///
/// ```
/// let o = glm_sim::SvgOptions::default();
/// assert_eq!(o.pixels_per_metre, 40.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Scale, pixels per metre. Default 40.
    pub pixels_per_metre: f64,
    /// Margin around the world's bounding box, metres. Default 0.6.
    pub margin: f64,
    /// Draw each wall's label next to its midpoint. Default true.
    pub labels: bool,
    /// Title written at the top left (empty: none). Default empty.
    pub title: String,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions {
            pixels_per_metre: 40.0,
            margin: 0.6,
            labels: true,
            title: String::new(),
        }
    }
}

/// One scan to draw: the pose it was taken from and its reading points in the world
/// frame (max-range readings left out by the caller).
///
/// ```
/// let s = glm_sim::SvgScan { pose: glm_fit::Pose2::identity(), points: vec![] };
/// assert!(s.points.is_empty());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SvgScan {
    /// `world_from_robot` of the scan.
    pub pose: Pose2,
    /// Reading points, world frame, metres.
    pub points: Vec<Point2>,
}

/// Renders walls (black, labelled), the trajectory (blue polyline of true poses) and
/// one scan (red points, green robot) as a standalone SVG document. The output is
/// deterministic (fixed decimals).
///
/// ```
/// let b = glm_sim::benchmark();
/// let svg = glm_sim::render_svg(&b.world, &[], None, &glm_sim::SvgOptions::default());
/// assert!(svg.starts_with("<svg") && svg.contains(">28</text>"));
/// ```
pub fn render_svg(
    world: &World,
    path: &[Pose2],
    scan: Option<&SvgScan>,
    options: &SvgOptions,
) -> String {
    let (mut lo, mut hi) = world.bounds();
    for p in path {
        lo.x = lo.x.min(p.x());
        lo.y = lo.y.min(p.y());
        hi.x = hi.x.max(p.x());
        hi.y = hi.y.max(p.y());
    }
    let m = options.margin.max(0.0);
    let k = if options.pixels_per_metre.is_finite() && options.pixels_per_metre > 0.0 {
        options.pixels_per_metre
    } else {
        40.0
    };
    let width = (hi.x - lo.x + 2.0 * m) * k;
    let height = (hi.y - lo.y + 2.0 * m) * k;
    let tx = |x: f64| (x - lo.x + m) * k;
    let ty = |y: f64| (hi.y - y + m) * k;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    if !options.title.is_empty() {
        let _ = writeln!(
            s,
            r#"<text x="6" y="16" font-family="sans-serif" font-size="13" fill="black">{}</text>"#,
            escape(&options.title)
        );
    }
    // Scale bar: 1 m.
    let _ = writeln!(
        s,
        r#"<g stroke="black" stroke-width="1.5"><line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}"/></g><text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="10">1 m</text>"#,
        width - k - 10.0,
        height - 8.0,
        width - 10.0,
        height - 8.0,
        width - k - 10.0,
        height - 12.0
    );
    let _ = writeln!(
        s,
        r#"<g stroke="black" stroke-width="2" stroke-linecap="round">"#
    );
    for w in world.walls() {
        let _ = writeln!(
            s,
            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}"/>"#,
            tx(w.start().x),
            ty(w.start().y),
            tx(w.end().x),
            ty(w.end().y)
        );
    }
    let _ = writeln!(s, "</g>");
    if path.len() > 1 {
        let mut pts = String::new();
        for p in path {
            let _ = write!(pts, "{:.1},{:.1} ", tx(p.x()), ty(p.y()));
        }
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="royalblue" stroke-width="1.2" stroke-dasharray="4 2"/>"#,
            pts.trim_end()
        );
    }
    if let Some(scan) = scan {
        let _ = writeln!(s, r#"<g fill="crimson">"#);
        for p in &scan.points {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{:.1}" r="1.3"/>"#,
                tx(p.x),
                ty(p.y)
            );
        }
        let _ = writeln!(s, "</g>");
        let (px, py) = (tx(scan.pose.x()), ty(scan.pose.y()));
        let (sn, cs) = scan.pose.theta().sin_cos();
        let _ = writeln!(
            s,
            r#"<circle cx="{px:.1}" cy="{py:.1}" r="5" fill="seagreen"/><line x1="{px:.1}" y1="{py:.1}" x2="{:.1}" y2="{:.1}" stroke="seagreen" stroke-width="2"/>"#,
            px + 12.0 * cs,
            py - 12.0 * sn
        );
    }
    if options.labels {
        let _ = writeln!(
            s,
            r#"<g font-family="sans-serif" font-size="11" fill="darkred" text-anchor="middle">"#
        );
        for w in world.walls() {
            // Offset the label along the wall's normal so it does not sit on the line.
            let d = w.end() - w.start();
            let len = d.norm().max(1e-12);
            let (nx, ny) = (-d.y / len, d.x / len);
            let mid = glm_fit::Point2::new(
                0.5 * (w.start().x + w.end().x) + 0.22 * nx,
                0.5 * (w.start().y + w.end().y) + 0.22 * ny,
            );
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" dominant-baseline="middle">{}</text>"#,
                tx(mid.x),
                ty(mid.y),
                w.label()
            );
        }
        let _ = writeln!(s, "</g>");
    }
    s.push_str("</svg>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
