//! `world.svg`: a world, a trajectory and one scan, drawn with glm-io's SVG writer.
use glm_fit::{Point2, Pose2};
use glm_io::{Frame, SvgAttrs, SvgDoc};
use glm_sim::World;

/// What to draw besides the walls, and how. Defaults: 40 px per metre, 0.6 m margin,
/// labels shown.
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
#[derive(Debug, Clone, PartialEq)]
pub struct SvgScan {
    /// `world_from_robot` of the scan.
    pub pose: Pose2,
    /// Reading points, world frame, metres.
    pub points: Vec<Point2>,
}

/// Renders walls (black, labelled), the trajectory (blue dashed polyline of true
/// poses) and one scan (red points, green robot) as a standalone SVG document.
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
    let frame = Frame {
        x0: lo.x - m,
        y1: hi.y + m,
        scale: k,
        left: 0.0,
        top: 0.0,
    };
    let px = |p: Point2| frame.px(p);
    let font = || SvgAttrs::new().attr("font-family", "sans-serif");
    let mut doc = SvgDoc::new(width, height, SvgAttrs::new());
    doc.background("white");
    if !options.title.is_empty() {
        doc.text(
            (6.0, 16.0),
            &options.title,
            &font().font_size(13.0).fill("black"),
        );
    }
    // Scale bar: 1 m.
    doc.line(
        (width - k - 10.0, height - 8.0),
        (width - 10.0, height - 8.0),
        &SvgAttrs::new().stroke("black").stroke_width(1.5),
    );
    doc.text(
        (width - k - 10.0, height - 12.0),
        "1 m",
        &font().font_size(10.0),
    );
    doc.group(
        &SvgAttrs::new()
            .stroke("black")
            .stroke_width(2.0)
            .round_caps(),
    );
    // Walls to 0.01 px: the recessed door is 4 cm (1.6 px at 40 px/m) from its wall.
    doc.set_decimals(2);
    for w in world.walls() {
        doc.line(px(w.start()), px(w.end()), &SvgAttrs::new());
    }
    doc.set_decimals(1);
    doc.end_group();
    if path.len() > 1 {
        doc.polyline(
            path.iter().map(|p| px(Point2::new(p.x(), p.y()))),
            &SvgAttrs::new()
                .fill("none")
                .stroke("royalblue")
                .stroke_width(1.2)
                .attr("stroke-dasharray", "4 2"),
        );
    }
    if let Some(scan) = scan {
        doc.group(&SvgAttrs::new().fill("crimson"));
        for p in &scan.points {
            doc.circle(px(*p), 1.3, &SvgAttrs::new());
        }
        doc.end_group();
        let (x, y) = px(Point2::new(scan.pose.x(), scan.pose.y()));
        let (sn, cs) = scan.pose.theta().sin_cos();
        doc.circle((x, y), 5.0, &SvgAttrs::new().fill("seagreen"));
        doc.line(
            (x, y),
            (x + 12.0 * cs, y - 12.0 * sn),
            &SvgAttrs::new().stroke("seagreen").stroke_width(2.0),
        );
    }
    if options.labels {
        doc.group(
            &font()
                .font_size(11.0)
                .fill("darkred")
                .attr("text-anchor", "middle"),
        );
        for w in world.walls() {
            // Offset the label along the wall's normal so it does not sit on the line.
            let d = w.end() - w.start();
            let len = d.norm().max(1e-12);
            let (nx, ny) = (-d.y / len, d.x / len);
            let mid = Point2::new(
                0.5 * (w.start().x + w.end().x) + 0.22 * nx,
                0.5 * (w.start().y + w.end().y) + 0.22 * ny,
            );
            doc.text(
                px(mid),
                &w.label().to_string(),
                &SvgAttrs::new().attr("dominant-baseline", "middle"),
            );
        }
        doc.end_group();
    }
    doc.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_every_wall_and_label() {
        let b = glm_sim::benchmark();
        let svg = render_svg(&b.world, &[], None, &SvgOptions::default());
        assert!(svg.starts_with("<svg") && svg.contains(">28</text>"));
        assert_eq!(svg.matches("<line").count(), 29 + 1); // walls + scale bar
    }
}
