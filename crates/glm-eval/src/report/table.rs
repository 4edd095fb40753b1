//! The [`Table`] type and its Markdown and HTML rendering, and the cell formats every
//! table shares.

/// A table: a caption, column headers and rows of cells (already formatted).
///
/// ```
/// use glm_eval::report::Table;
/// let t = Table { caption: "T".into(), headers: vec!["a".into(), "b".into()], rows: vec![vec!["1".into(), "2".into()]] };
/// assert!(t.to_markdown().contains("| 1 | 2 |"));
/// assert!(t.to_html().contains("<td>2</td>"));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Caption (plain text).
    pub caption: String,
    /// Column headers.
    pub headers: Vec<String>,
    /// Rows; each has one cell per header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// GitHub-flavoured Markdown, caption in bold above the table.
    ///
    /// ```
    /// let t = glm_eval::report::Table { caption: "C".into(), headers: vec!["h".into()], rows: vec![] };
    /// assert!(t.to_markdown().starts_with("**C**"));
    /// ```
    pub fn to_markdown(&self) -> String {
        let mut s = format!("**{}**\n\n", self.caption);
        s += &format!("| {} |\n", self.headers.join(" | "));
        s += &format!(
            "|{}\n",
            self.headers.iter().map(|_| "---|").collect::<String>()
        );
        for r in &self.rows {
            s += &format!("| {} |\n", r.join(" | "));
        }
        s
    }

    /// An HTML `<table>` with a `<caption>`; cells are escaped.
    ///
    /// ```
    /// let t = glm_eval::report::Table { caption: "a<b".into(), headers: vec![], rows: vec![] };
    /// assert!(t.to_html().contains("a&lt;b"));
    /// ```
    pub fn to_html(&self) -> String {
        let mut s = format!(
            "<table>\n<caption>{}</caption>\n<tr>",
            escape(&self.caption)
        );
        for h in &self.headers {
            s += &format!("<th>{}</th>", escape(h));
        }
        s += "</tr>\n";
        for r in &self.rows {
            s += "<tr>";
            for c in r {
                s += &format!("<td>{}</td>", escape(c));
            }
            s += "</tr>\n";
        }
        s += "</table>\n";
        s
    }
}

/// Escapes `&`, `<`, `>` and `"` for HTML and SVG text.
///
/// ```
/// assert_eq!(glm_eval::report::escape("<&>"), "&lt;&amp;&gt;");
/// ```
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The display name of a registry name, as the thesis writes it: `smsm` → `SMSM`,
/// `lt+clus` → `LT + Clus.`, `wsac-ge/window` → `WSAC-GE/window`. The thesis's own
/// two say which configuration ran: `wsac` → `WSAC, GLM` (the extended defaults),
/// `wsac/thesis` → `WSAC, thesis` (the algorithm as written).
///
/// ```
/// use glm_eval::report::display_name;
/// assert_eq!(display_name("ransac+clus"), "RANSAC + Clus.");
/// assert_eq!(display_name("wsac-ge"), "WSAC-GE, GLM");
/// assert_eq!(display_name("wsac-ge/thesis"), "WSAC-GE, thesis");
/// assert_eq!(display_name("wsac-ge/no-penalty"), "WSAC-GE/no-penalty");
/// ```
pub fn display_name(name: &str) -> String {
    let (base, variant) = match name.split_once('/') {
        Some((b, v)) => (b, Some(v)),
        None => (name, None),
    };
    let base = match base.strip_suffix("+clus") {
        Some(b) => format!("{} + Clus.", b.to_uppercase()),
        None => base.to_uppercase(),
    };
    match (name, variant) {
        ("wsac" | "wsac-ge", _) => format!("{base}, GLM"),
        (_, Some("thesis")) if base.starts_with("WSAC") => format!("{base}, thesis"),
        (_, Some(v)) => format!("{base}/{v}"),
        (_, None) => base,
    }
}

/// The plain display name of a method of the thesis (its published rows): `wsac` →
/// `WSAC`, without our configuration's suffix.
pub(crate) fn thesis_name(name: &str) -> String {
    display_name(name).trim_end_matches(", GLM").to_string()
}

/// A value with `digits` decimals, or "—" when absent.
pub(crate) fn opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(v) => format!("{v:.digits$}"),
        None => "—".to_string(),
    }
}

/// A fraction in [0, 1] as a percentage with one decimal.
pub(crate) fn pct(v: f64) -> String {
    format!("{:.1} %", 100.0 * v)
}
