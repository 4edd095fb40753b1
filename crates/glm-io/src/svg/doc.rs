//! A small SVG document builder: the one place that writes SVG markup. Figures give
//! pixel coordinates (y down, as in SVG); [`Frame`] maps metres (y up) to pixels.
//! Coordinates are written with a fixed number of decimals, so the same figure gives
//! the same bytes.
use glm_fit::Point2;
use std::fmt::{Display, Write as _};

/// Presentation attributes of an element or group (`fill`, `stroke`, …), written in
/// the order given.
///
/// ```
/// let s = glm_io::SvgAttrs::new().fill("none").stroke("black").stroke_width(1.5);
/// assert_eq!(s.to_string(), r#" fill="none" stroke="black" stroke-width="1.5""#);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SvgAttrs {
    attrs: Vec<(&'static str, String)>,
}

impl SvgAttrs {
    /// No attributes.
    pub fn new() -> SvgAttrs {
        SvgAttrs::default()
    }

    /// Any attribute; the value is escaped.
    pub fn attr(mut self, name: &'static str, value: impl Display) -> SvgAttrs {
        self.attrs.push((name, escape(&value.to_string())));
        self
    }

    /// `fill`.
    pub fn fill(self, colour: &str) -> SvgAttrs {
        self.attr("fill", colour)
    }

    /// `stroke`.
    pub fn stroke(self, colour: &str) -> SvgAttrs {
        self.attr("stroke", colour)
    }

    /// `stroke-width`, px.
    pub fn stroke_width(self, px: f64) -> SvgAttrs {
        self.attr("stroke-width", px)
    }

    /// `stroke-linecap="round"`.
    pub fn round_caps(self) -> SvgAttrs {
        self.attr("stroke-linecap", "round")
    }

    /// `font-size`, px.
    pub fn font_size(self, px: f64) -> SvgAttrs {
        self.attr("font-size", px)
    }
}

impl Display for SvgAttrs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (k, v) in &self.attrs {
            write!(f, " {k}=\"{v}\"")?;
        }
        Ok(())
    }
}

/// Escapes text for SVG content and attribute values.
///
/// ```
/// assert_eq!(glm_io::svg_escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
/// ```
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// An SVG document being written: elements in drawing order, groups nested.
///
/// ```
/// use glm_io::{SvgAttrs, SvgDoc};
/// let mut doc = SvgDoc::new(200.0, 100.0, SvgAttrs::new().attr("font-family", "sans-serif"));
/// doc.background("white");
/// doc.line((10.0, 10.0), (190.0, 10.0), &SvgAttrs::new().stroke("black"));
/// doc.group(&SvgAttrs::new().fill("crimson"));
/// doc.circle((50.0, 50.0), 2.0, &SvgAttrs::new());
/// doc.end_group();
/// doc.text((5.0, 95.0), "1 < 2", &SvgAttrs::new().font_size(11.0));
/// let svg = doc.finish();
/// assert!(svg.starts_with(r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" viewBox="0 0 200 100" font-family="sans-serif">"#));
/// assert!(svg.contains(r#"<circle cx="50.0" cy="50.0" r="2"/>"#) && svg.contains("1 &lt; 2"));
/// assert!(svg.ends_with("</g>\n<text x=\"5.0\" y=\"95.0\" font-size=\"11\">1 &lt; 2</text>\n</svg>\n"));
/// ```
#[derive(Debug, Clone)]
pub struct SvgDoc {
    out: String,
    decimals: usize,
    open_groups: usize,
}

impl SvgDoc {
    /// A `width` × `height` px document (view box the same), with attributes for the
    /// root element (e.g. a default font).
    pub fn new(width: f64, height: f64, root: SvgAttrs) -> SvgDoc {
        let mut out = String::with_capacity(1 << 14);
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}"{root}>"#
        );
        SvgDoc {
            out,
            decimals: 1,
            open_groups: 0,
        }
    }

    /// Decimals of coordinates (default 1: a tenth of a pixel).
    pub fn set_decimals(&mut self, decimals: usize) -> &mut Self {
        self.decimals = decimals;
        self
    }

    fn num(&mut self, v: f64) {
        let d = self.decimals;
        let _ = write!(self.out, "{v:.d$}");
    }

    fn xy(&mut self, name_x: &str, name_y: &str, (x, y): (f64, f64)) {
        let _ = write!(self.out, " {name_x}=\"");
        self.num(x);
        let _ = write!(self.out, "\" {name_y}=\"");
        self.num(y);
        self.out.push('"');
    }

    fn point_list(&mut self, points: impl IntoIterator<Item = (f64, f64)>) {
        for (i, (x, y)) in points.into_iter().enumerate() {
            if i > 0 {
                self.out.push(' ');
            }
            self.num(x);
            self.out.push(',');
            self.num(y);
        }
    }

    /// A rectangle filling the whole document.
    pub fn background(&mut self, colour: &str) -> &mut Self {
        let _ = writeln!(
            self.out,
            r#"<rect width="100%" height="100%" fill="{}"/>"#,
            escape(colour)
        );
        self
    }

    /// A rectangle with top-left corner `at`.
    pub fn rect(&mut self, at: (f64, f64), width: f64, height: f64, a: &SvgAttrs) -> &mut Self {
        self.out.push_str("<rect");
        self.xy("x", "y", at);
        self.xy("width", "height", (width, height));
        let _ = writeln!(self.out, "{a}/>");
        self
    }

    /// A line from `from` to `to`.
    pub fn line(&mut self, from: (f64, f64), to: (f64, f64), a: &SvgAttrs) -> &mut Self {
        self.out.push_str("<line");
        self.xy("x1", "y1", from);
        self.xy("x2", "y2", to);
        let _ = writeln!(self.out, "{a}/>");
        self
    }

    /// A polyline through `points` (`fill="none"` unless `a` says otherwise).
    pub fn polyline(
        &mut self,
        points: impl IntoIterator<Item = (f64, f64)>,
        a: &SvgAttrs,
    ) -> &mut Self {
        self.out.push_str("<polyline points=\"");
        self.point_list(points);
        let _ = writeln!(self.out, "\"{a}/>");
        self
    }

    /// A closed polygon.
    pub fn polygon(
        &mut self,
        points: impl IntoIterator<Item = (f64, f64)>,
        a: &SvgAttrs,
    ) -> &mut Self {
        self.out.push_str("<polygon points=\"");
        self.point_list(points);
        let _ = writeln!(self.out, "\"{a}/>");
        self
    }

    /// A circle of radius `r` px.
    pub fn circle(&mut self, centre: (f64, f64), r: f64, a: &SvgAttrs) -> &mut Self {
        self.out.push_str("<circle");
        self.xy("cx", "cy", centre);
        let _ = writeln!(self.out, " r=\"{r}\"{a}/>");
        self
    }

    /// Many dots of diameter `size` px in one element (a path of zero-length round-capped
    /// strokes, colour `colour`): compact for thousands of points.
    pub fn dots(
        &mut self,
        points: impl IntoIterator<Item = (f64, f64)>,
        size: f64,
        colour: &str,
    ) -> &mut Self {
        let _ = write!(
            self.out,
            r#"<path fill="none" stroke="{}" stroke-width="{size:.2}" stroke-linecap="round" d=""#,
            escape(colour)
        );
        for (x, y) in points {
            self.out.push('M');
            self.num(x);
            self.out.push(' ');
            self.num(y);
            self.out.push_str("h0");
        }
        self.out.push_str("\"/>\n");
        self
    }

    /// A text at `at` (its baseline start, or as `a` anchors it); the text is escaped.
    pub fn text(&mut self, at: (f64, f64), text: &str, a: &SvgAttrs) -> &mut Self {
        self.out.push_str("<text");
        self.xy("x", "y", at);
        let _ = writeln!(self.out, "{a}>{}</text>", escape(text));
        self
    }

    /// Opens a group whose attributes its elements inherit; close it with
    /// [`SvgDoc::end_group`] (or let [`SvgDoc::finish`] close it).
    pub fn group(&mut self, a: &SvgAttrs) -> &mut Self {
        let _ = writeln!(self.out, "<g{a}>");
        self.open_groups += 1;
        self
    }

    /// Closes the innermost open group (no-op when none is open).
    pub fn end_group(&mut self) -> &mut Self {
        if self.open_groups > 0 {
            self.open_groups -= 1;
            self.out.push_str("</g>\n");
        }
        self
    }

    /// The document text, every open group closed.
    pub fn finish(mut self) -> String {
        while self.open_groups > 0 {
            self.end_group();
        }
        self.out.push_str("</svg>\n");
        self.out
    }
}

/// Maps a rectangle of the plane (metres, y up) onto pixels (y down): `x0` and `y1`
/// (the top-left corner of the drawing) go to `(left, top)`, `scale` px per metre.
///
/// ```
/// let f = glm_io::Frame { x0: -1.0, y1: 2.0, scale: 10.0, left: 5.0, top: 5.0 };
/// assert_eq!(f.px(glm_fit::Point2::new(0.0, 0.0)), (15.0, 25.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Smallest x drawn, m.
    pub x0: f64,
    /// Largest y drawn, m.
    pub y1: f64,
    /// Pixels per metre.
    pub scale: f64,
    /// Pixel column of `x0`.
    pub left: f64,
    /// Pixel row of `y1`.
    pub top: f64,
}

impl Frame {
    /// The pixel position of `p`.
    pub fn px(&self, p: Point2) -> (f64, f64) {
        (
            self.left + (p.x - self.x0) * self.scale,
            self.top + (self.y1 - p.y) * self.scale,
        )
    }
}
