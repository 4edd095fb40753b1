//! SVG figures in the style of thesis fig. 5.3: the ideal map of one scan beside the
//! maps extracted by several methods, whole and zoomed where they differ; and a
//! per-wall error chart (table 5.3 as bars).
//!
//! Panels are drawn in the sensor frame, the sensor looking up the page (x forward =
//! up, y left = left).
use crate::report::Figure;
use crate::{Dataset, LabelledWall, MethodRun, Results, seen_parts};
use glm_extract::LineMap;
use glm_fit::Point2;
use glm_io::{SvgAttrs, SvgDoc};

/// An axis-aligned box of the sensor frame (m).
///
/// ```
/// let b = glm_eval::figures::Rect::around(&[glm_fit::Point2::new(1.0, 2.0)], 0.5);
/// assert_eq!((b.x0, b.x1, b.y0, b.y1), (0.5, 1.5, 1.5, 2.5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Smallest x (forward) (m).
    pub x0: f64,
    /// Largest x (m).
    pub x1: f64,
    /// Smallest y (left) (m).
    pub y0: f64,
    /// Largest y (m).
    pub y1: f64,
}

impl Rect {
    /// The bounding box of `points` grown by `margin` on every side (a 1 m box at the
    /// origin when there is no finite point).
    ///
    /// ```
    /// let b = glm_eval::figures::Rect::around(&[], 0.0);
    /// assert_eq!(b.x1 - b.x0, 1.0);
    /// ```
    pub fn around(points: &[Point2], margin: f64) -> Rect {
        let mut r = Rect {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
        };
        for p in points.iter().filter(|p| p.x.is_finite() && p.y.is_finite()) {
            r.x0 = r.x0.min(p.x);
            r.x1 = r.x1.max(p.x);
            r.y0 = r.y0.min(p.y);
            r.y1 = r.y1.max(p.y);
        }
        if !r.x0.is_finite() {
            return Rect {
                x0: -0.5,
                x1: 0.5,
                y0: -0.5,
                y1: 0.5,
            };
        }
        Rect {
            x0: r.x0 - margin,
            x1: r.x1 + margin,
            y0: r.y0 - margin,
            y1: r.y1 + margin,
        }
    }

    /// True when `p` lies inside.
    ///
    /// ```
    /// let b = glm_eval::figures::Rect { x0: 0.0, x1: 1.0, y0: 0.0, y1: 1.0 };
    /// assert!(b.contains(&glm_fit::Point2::new(0.5, 0.5)));
    /// ```
    pub fn contains(&self, p: &Point2) -> bool {
        p.x >= self.x0 && p.x <= self.x1 && p.y >= self.y0 && p.y <= self.y1
    }
}

/// One panel: a title and a map (`None` for the ideal map).
struct Panel<'a> {
    title: String,
    map: Option<&'a LineMap>,
}

const PANEL: f64 = 360.0;

/// Draws the ideal map of scan `index` and the maps `maps` (title, map), 2 columns,
/// restricted to `view` (sensor frame). Points: grey; unassociated points of a map:
/// orange; segments that correspond to a wall: blue; segments that do not: red.
///
/// ```
/// use glm_eval::figures::{Rect, scan_figure};
/// use glm_eval::{BeamTruth, Dataset, LabelledWall, ScanCase};
/// use glm_extract::{Scan, ScanGeometry};
/// use glm_fit::{Point2, Pose2, Segment};
/// let w = LabelledWall::new(0, Segment::from_endpoints(Point2::new(2.0, -9.0), Point2::new(2.0, 9.0)).unwrap()).unwrap();
/// let scan = Scan::new(ScanGeometry::sick_lms(), vec![3.0; 361]).unwrap();
/// let case = ScanCase::new(scan, Pose2::identity(), vec![BeamTruth { case_c: true, hit: Some(0) }; 361]).unwrap();
/// let d = Dataset::new("w", vec![w], vec![case], Default::default(), Default::default()).unwrap();
/// let svg = scan_figure(&d, 0, &[], Rect { x0: 0.0, x1: 3.0, y0: -2.0, y1: 2.0 }, "t");
/// assert!(svg.starts_with("<svg") && svg.contains("Ideal map"));
/// ```
pub fn scan_figure(
    data: &Dataset,
    index: usize,
    maps: &[(String, &LineMap)],
    view: Rect,
    title: &str,
) -> String {
    let mut panels = vec![Panel {
        title: "(a) Ideal map".into(),
        map: None,
    }];
    for (k, (t, m)) in maps.iter().enumerate() {
        panels.push(Panel {
            title: format!(
                "({}) {}",
                char::from(b'b'.saturating_add(k.min(24) as u8)),
                t
            ),
            map: Some(m),
        });
    }
    let cols = if panels.len() > 1 { 2 } else { 1 };
    let rows = panels.len().div_ceil(cols);
    // Scale: keep the aspect ratio, the sensor looking up (x up, y to the left); each
    // frame takes the view's shape, so a wide view fills a wide, short frame.
    let (du, dv) = (view.y1 - view.y0, view.x1 - view.x0);
    let side = PANEL - 20.0;
    let scale = side / du.max(dv).max(1e-6);
    let (frame_w, frame_h) = (du * scale, dv * scale);
    let pitch = frame_h + 44.0;
    let w = cols as f64 * PANEL;
    let h = rows as f64 * pitch + 28.0;
    let mut doc = SvgDoc::new(
        w,
        h,
        SvgAttrs::new()
            .attr("font-family", "sans-serif")
            .font_size(13.0),
    );
    doc.rect((0.0, 0.0), w, h, &SvgAttrs::new().fill("white"));
    doc.text(
        (8.0, 18.0),
        title,
        &SvgAttrs::new().font_size(14.0).attr("font-weight", "bold"),
    );
    let Some(case) = data.cases().get(index) else {
        return doc.finish();
    };
    let scan = case.scan();
    let walls = data.scorer().walls_in_sensor(case.world_from_sensor());
    let ideal = seen_parts(&walls, scan.angles(), case.beams());
    for (k, p) in panels.iter().enumerate() {
        let ox = (k % cols) as f64 * PANEL + 10.0 + (side - frame_w) / 2.0;
        let oy = 28.0 + (k / cols) as f64 * pitch;
        let to = |q: &Point2| -> (f64, f64) {
            (
                ox + (view.y1 - q.y) * scale,
                oy + 20.0 + (view.x1 - q.x) * scale,
            )
        };
        doc.group(&SvgAttrs::new());
        doc.text((ox, oy + 14.0), &p.title, &SvgAttrs::new());
        doc.rect(
            (ox, oy + 20.0),
            frame_w,
            frame_h,
            &SvgAttrs::new().fill("none").stroke("#ccc"),
        );
        let inside = |q: &Point2| view.contains(q);
        let unassoc: Vec<usize> = p.map.map(|m| m.unassociated().to_vec()).unwrap_or_default();
        for (i, q) in scan.valid_points() {
            if !inside(&q) {
                continue;
            }
            let is_un = p.map.is_some() && unassoc.binary_search(&i).is_ok();
            let (r, c) = if is_un {
                (2.0, "#e08000")
            } else {
                (1.3, "#999")
            };
            doc.circle(to(&q), r, &SvgAttrs::new().fill(c));
        }
        match p.map {
            None => {
                for wseg in &ideal {
                    line(
                        &mut doc,
                        &to,
                        &view,
                        wseg.segment().start(),
                        wseg.segment().end(),
                        "#000",
                    );
                    let m = wseg.segment().midpoint();
                    if inside(&m) {
                        let (x, y) = to(&m);
                        doc.text(
                            (x + 4.0, y - 4.0),
                            &wseg.label().to_string(),
                            &SvgAttrs::new().font_size(11.0).fill("#444"),
                        );
                    }
                }
            }
            Some(m) => {
                let score = data.scorer().score_lines(&walls, m.lines(), &[]);
                for (k, l) in m.lines().iter().enumerate() {
                    let ok = score.matches.iter().any(|c| c.line == k);
                    let colour = if ok { "#1f5fbf" } else { "#d02020" };
                    line(
                        &mut doc,
                        &to,
                        &view,
                        l.segment.start(),
                        l.segment.end(),
                        colour,
                    );
                    for q in [l.segment.start(), l.segment.end()] {
                        if inside(&q) {
                            doc.circle(to(&q), 2.5, &SvgAttrs::new().fill(colour));
                        }
                    }
                }
            }
        }
        // The sensor, if in view: a triangle pointing up the page.
        let o = Point2::origin();
        if inside(&o) {
            let (x, y) = to(&o);
            doc.polygon(
                [(x, y - 6.0), (x - 5.0, y + 4.0), (x + 5.0, y + 4.0)],
                &SvgAttrs::new().fill("#2a2"),
            );
        }
        doc.end_group();
    }
    doc.finish()
}

/// Clips segment a–b to `view` (Liang–Barsky); `None` when it lies wholly outside.
fn clip(view: &Rect, a: Point2, b: Point2) -> Option<(Point2, Point2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - view.x0),
        (d.x, view.x1 - a.x),
        (-d.y, a.y - view.y0),
        (d.y, view.y1 - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

/// Draws a 2.5 px segment clipped to `view`; segments wholly outside are skipped.
fn line(
    doc: &mut SvgDoc,
    to: &dyn Fn(&Point2) -> (f64, f64),
    view: &Rect,
    a: Point2,
    b: Point2,
    colour: &str,
) {
    let Some((a, b)) = clip(view, a, b) else {
        return;
    };
    doc.line(
        to(&a),
        to(&b),
        &SvgAttrs::new()
            .stroke(colour)
            .stroke_width(2.5)
            .round_caps(),
    );
}

/// Picks the scan where the maps of `runs` disagree most: the largest spread of line
/// counts plus the number of lines without a correspondent, over the methods, among
/// the scans where every method found at least 3 lines (all scans when there is none);
/// ties go to the smaller index. `None` when there is no run or no scan.
///
/// ```
/// assert_eq!(glm_eval::figures::pick_scan(&[]), None);
/// ```
pub fn pick_scan(runs: &[&MethodRun]) -> Option<usize> {
    let n = runs.iter().map(|r| r.scans.len()).min()?;
    let score = |i: usize| {
        let lines: Vec<usize> = runs.iter().map(|r| r.scans[i].lines).collect();
        let spread = lines.iter().max().unwrap_or(&0) - lines.iter().min().unwrap_or(&0);
        let wrong: usize = runs
            .iter()
            .map(|r| r.scans[i].lines - r.scans[i].matches.len())
            .sum();
        (spread + wrong, i)
    };
    let best = |ok: &dyn Fn(usize) -> bool| {
        (0..n)
            .filter(|&i| ok(i))
            .map(score)
            .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
            .map(|x| x.1)
    };
    best(&|i| runs.iter().all(|r| r.scans[i].lines >= 3)).or_else(|| best(&|_| true))
}

/// The zoom box of scan `index`: around the seen part of the wall whose number of
/// corresponding segments differs most between `maps` (ties: longer seen part, then
/// smaller label): a square centred on its seen part, of side 0.6 × its seen length
/// clamped to [1, 3] m; `None` when no wall differs.
///
/// ```
/// use glm_eval::Dataset;
/// let d = Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
/// assert!(glm_eval::figures::zoom_box(&d, 0, &[]).is_none());
/// ```
pub fn zoom_box(data: &Dataset, index: usize, maps: &[&LineMap]) -> Option<Rect> {
    let case = data.cases().get(index)?;
    let walls = data.scorer().walls_in_sensor(case.world_from_sensor());
    let parts = seen_parts(&walls, case.scan().angles(), case.beams());
    let scores: Vec<_> = maps
        .iter()
        .map(|m| data.scorer().score_lines(&walls, m.lines(), &[]))
        .collect();
    let mut best: Option<(usize, f64, &LabelledWall)> = None;
    for p in &parts {
        let counts: Vec<usize> = scores
            .iter()
            .map(|s| s.matches.iter().filter(|c| c.label == p.label()).count())
            .collect();
        let spread = counts.iter().max()? - counts.iter().min()?;
        if spread == 0 {
            continue;
        }
        let len = p.segment().length();
        let better = match best {
            None => true,
            Some((bs, bl, _)) => spread > bs || (spread == bs && len > bl),
        };
        if better {
            best = Some((spread, len, p));
        }
    }
    let (_, len, p) = best?;
    let half = 0.5 * (0.6 * len).clamp(1.0, 3.0);
    Some(Rect::around(&[p.segment().midpoint()], half))
}

/// The full view of a scan: the case-C hit area (the ideal map) with a 0.3 m margin.
///
/// ```
/// use glm_eval::Dataset;
/// let d = Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
/// assert!(glm_eval::figures::full_view(&d, 0).is_none());
/// ```
pub fn full_view(data: &Dataset, index: usize) -> Option<Rect> {
    let case = data.cases().get(index)?;
    let walls = data.scorer().walls_in_sensor(case.world_from_sensor());
    let parts = seen_parts(&walls, case.scan().angles(), case.beams());
    let mut pts: Vec<Point2> = parts
        .iter()
        .flat_map(|p| [p.segment().start(), p.segment().end()])
        .collect();
    pts.push(Point2::origin());
    Some(Rect::around(&pts, 0.3))
}

/// A bar chart of mean |Δr| per wall (mm) for the given methods (table 5.3 as a
/// figure); walls a method never found get no bar.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::figures::per_wall_chart(&r, &["smsm"]).starts_with("<svg"));
/// ```
pub fn per_wall_chart(results: &Results, methods: &[&str]) -> String {
    let ms: Vec<_> = methods.iter().filter_map(|n| results.method(n)).collect();
    let labels: Vec<u32> = ms
        .first()
        .map(|m| m.per_wall.iter().map(|w| w.label).collect())
        .unwrap_or_default();
    let max = ms
        .iter()
        .flat_map(|m| m.per_wall.iter().filter_map(|w| w.mean_abs_dr_mm))
        .fold(1.0f64, f64::max);
    let colours = ["#d08020", "#2070c0", "#20a040", "#a040a0", "#808080"];
    let (w, h, left, bottom) = (60.0 + labels.len().max(1) as f64 * 26.0, 300.0, 44.0, 40.0);
    let plot_h = h - bottom - 40.0;
    let mut doc = SvgDoc::new(
        w,
        h,
        SvgAttrs::new()
            .attr("font-family", "sans-serif")
            .font_size(11.0),
    );
    doc.rect((0.0, 0.0), w, h, &SvgAttrs::new().fill("white"));
    doc.text(
        (8.0, 16.0),
        &format!("mean abs Δr per wall [mm] (max {max:.1})"),
        &SvgAttrs::new().font_size(13.0).attr("font-weight", "bold"),
    );
    for (k, m) in ms.iter().enumerate() {
        let x = left + k as f64 * 110.0;
        doc.rect(
            (x, 22.0),
            10.0,
            10.0,
            &SvgAttrs::new().fill(colours[k % colours.len()]),
        );
        doc.text(
            (x + 14.0, 31.0),
            &crate::report::display_name(&m.name),
            &SvgAttrs::new(),
        );
    }
    let base = h - bottom;
    doc.line(
        (left, base),
        (w - 10.0, base),
        &SvgAttrs::new().stroke("#000"),
    );
    // The y axis: ticks at a 1-2-5 step, at most five of them up to `max`.
    doc.line(
        (left, base),
        (left, base - plot_h),
        &SvgAttrs::new().stroke("#000"),
    );
    let raw = max / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|f| f * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil() as usize
    };
    for k in 0..=10 {
        let tick = k as f64 * step;
        if tick > max + 1e-9 {
            break;
        }
        let y = base - tick / max * plot_h;
        doc.line((left - 4.0, y), (left, y), &SvgAttrs::new().stroke("#000"));
        doc.text(
            (left - 6.0, y + 4.0),
            &format!("{tick:.decimals$}"),
            &SvgAttrs::new().attr("text-anchor", "end"),
        );
    }
    doc.text(
        (12.0, base - plot_h / 2.0),
        "mm",
        &SvgAttrs::new().attr("text-anchor", "middle"),
    );
    let bw = 22.0 / ms.len().max(1) as f64;
    for (j, label) in labels.iter().enumerate() {
        let x = left + 4.0 + j as f64 * 26.0;
        for (k, m) in ms.iter().enumerate() {
            if let Some(v) = m.per_wall.get(j).and_then(|p| p.mean_abs_dr_mm) {
                let bh = v / max * plot_h;
                doc.rect(
                    (x + k as f64 * bw, base - bh),
                    bw,
                    bh,
                    &SvgAttrs::new().fill(colours[k % colours.len()]),
                );
            }
        }
        doc.text(
            (x + 11.0, base + 14.0),
            &label.to_string(),
            &SvgAttrs::new().attr("text-anchor", "middle"),
        );
    }
    doc.finish()
}

/// The fig. 5.3 figures of a run: the scan where `methods` disagree most, whole and
/// zoomed (when a wall differs), plus the per-wall chart. `maps` are those methods'
/// maps of that scan (from [`crate::extract_case`]); `index` is the scan.
///
/// ```
/// use glm_eval::Dataset;
/// let d = Dataset::new("w", vec![], vec![], Default::default(), Default::default()).unwrap();
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let figs = glm_eval::figures::fig_5_3(&d, &r, 0, &[]);
/// assert_eq!(figs.len(), 1); // the chart only: no such scan
/// ```
pub fn fig_5_3(
    data: &Dataset,
    results: &Results,
    index: usize,
    maps: &[(String, &LineMap)],
) -> Vec<Figure> {
    let mut figs = Vec::new();
    if let Some(view) = full_view(data, index) {
        figs.push(Figure {
            file: "eval-fig53-scan.svg".into(),
            caption: format!(
                "Scan {index}: ideal map and extracted maps (cf. thesis fig. 5.3). Blue: \
                 segments with a corresponding wall; red: without; orange: unassociated points."
            ),
            svg: scan_figure(data, index, maps, view, &format!("Scan {index}")),
        });
        let only: Vec<&LineMap> = maps.iter().map(|m| m.1).collect();
        if let Some(z) = zoom_box(data, index, &only) {
            figs.push(Figure {
                file: "eval-fig53-zoom.svg".into(),
                caption: format!(
                    "Scan {index}, zoomed on the wall where the maps differ most (cf. thesis fig. 5.3)."
                ),
                svg: scan_figure(data, index, maps, z, &format!("Scan {index} (zoom)")),
            });
        }
    }
    figs.push(Figure {
        file: "eval-per-wall-dr.svg".into(),
        caption: "Mean abs Δr per wall (table 5.3 as bars).".into(),
        svg: per_wall_chart(results, &crate::report::THESIS_METHODS),
    });
    figs
}
