//! The thesis's comparison tables, ours beside the published ones, and the report
//! files (report.md, report.html) of a benchmark run (SPEC §4; thesis tables 3.1, 5.3,
//! 5.4).
//!
//! Tables are built as [`Table`]s and rendered either as Markdown (also what the
//! terminal shows) or as HTML.
use crate::{MethodResult, Results};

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
/// `lt+clus` → `LT + Clus.`, `wsac-ge/window` → `WSAC-GE/window`.
///
/// ```
/// use glm_eval::report::display_name;
/// assert_eq!(display_name("ransac+clus"), "RANSAC + Clus.");
/// assert_eq!(display_name("wsac-ge"), "WSAC-GE");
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
    match variant {
        Some(v) => format!("{base}/{v}"),
        None => base,
    }
}

/// One published row of thesis table 5.4 (thesis's own world, Celeron 1.1 GHz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thesis54 {
    /// Registry name of the method.
    pub name: &'static str,
    /// Largest time per scan (ms).
    pub max_ms: f64,
    /// Lines associated n_s.
    pub lines_associated: usize,
    /// Mean |Δr| (mm).
    pub mean_abs_dr_mm: f64,
    /// Mean |Δα| (°).
    pub mean_abs_da_deg: f64,
    /// Assertiveness (0–1).
    pub assertiveness: f64,
}

/// Thesis table 5.4 (as restated in SPEC §4).
///
/// ```
/// assert_eq!(glm_eval::report::THESIS_5_4[2].name, "wsac-ge");
/// ```
pub const THESIS_5_4: [Thesis54; 3] = [
    Thesis54 {
        name: "smsm",
        max_ms: 29.5,
        lines_associated: 1557,
        mean_abs_dr_mm: 6.37,
        mean_abs_da_deg: 0.2670,
        assertiveness: 0.874,
    },
    Thesis54 {
        name: "wsac",
        max_ms: 50.1,
        lines_associated: 1319,
        mean_abs_dr_mm: 5.37,
        mean_abs_da_deg: 0.1000,
        assertiveness: 0.992,
    },
    Thesis54 {
        name: "wsac-ge",
        max_ms: 94.5,
        lines_associated: 1620,
        mean_abs_dr_mm: 4.12,
        mean_abs_da_deg: 0.1323,
        assertiveness: 0.948,
    },
];

/// One published row of thesis table 3.1 (adapted from Nguyen et al. 2005: their data
/// and machine, not the thesis's world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thesis31 {
    /// Registry name of the method.
    pub name: &'static str,
    /// Mean time per scan (ms).
    pub ms: f64,
    /// Number of lines.
    pub lines: usize,
    /// σ_Δr (cm).
    pub sigma_dr_cm: f64,
    /// σ_Δα (°).
    pub sigma_da_deg: f64,
    /// Assertiveness (0–1).
    pub assertiveness: f64,
}

const fn t31(name: &'static str, ms: f64, lines: usize, sr: f64, sa: f64, a: f64) -> Thesis31 {
    Thesis31 {
        name,
        ms,
        lines,
        sigma_dr_cm: sr,
        sigma_da_deg: sa,
        assertiveness: a,
    }
}

/// Thesis table 3.1 (from Nguyen et al. 2005).
///
/// ```
/// assert_eq!(glm_eval::report::THESIS_3_1[0].name, "smsm");
/// ```
pub const THESIS_3_1: [Thesis31; 9] = [
    t31("smsm", 0.7, 641, 1.95, 0.74, 0.860),
    t31("lt", 3.0, 561, 2.04, 0.72, 0.778),
    t31("lt+clus", 1.6, 567, 2.04, 0.72, 0.792),
    t31("ransac", 34.5, 749, 1.68, 0.77, 0.756),
    t31("ransac+clus", 10.8, 547, 1.37, 0.70, 0.707),
    t31("ht", 125.0, 825, 1.63, 0.76, 0.820),
    t31("ht+clus", 111.1, 600, 1.51, 0.67, 0.795),
    t31("em", 1666.7, 1153, 2.09, 0.97, 0.786),
    t31("em+clus", 1428.6, 709, 1.58, 0.73, 0.803),
];

/// One row of thesis table 5.3: a wall label and, for SMSM, WSAC and WSAC-GE, the
/// pair (mean |Δr| mm, mean |Δα| °) or `None` when never found.
pub type Thesis53Row = (u32, [Option<(f64, f64)>; 3]);

/// Thesis table 5.3: per wall label, (mean |Δr| mm, mean |Δα| °) for SMSM, WSAC and
/// WSAC-GE; `None` = never found ("—"). Labels 14, 18 and 23 were never seen.
///
/// ```
/// let row = glm_eval::report::THESIS_5_3.iter().find(|r| r.0 == 2).unwrap();
/// assert!(row.1[2].is_none()); // WSAC-GE never found wall 2
/// ```
pub const THESIS_5_3: [Thesis53Row; 26] = [
    (
        0,
        [Some((0.88, 0.03)), Some((2.27, 0.10)), Some((1.05, 0.03))],
    ),
    (
        1,
        [Some((2.06, 0.29)), Some((1.33, 0.14)), Some((0.35, 0.04))],
    ),
    (2, [Some((23.04, 1.28)), Some((1.12, 0.14)), None]),
    (
        3,
        [Some((5.36, 0.16)), Some((3.10, 0.07)), Some((2.38, 0.06))],
    ),
    (
        4,
        [Some((9.28, 1.04)), Some((1.51, 0.06)), Some((1.16, 0.06))],
    ),
    (
        5,
        [Some((38.31, 1.83)), Some((32.04, 0.11)), Some((0.51, 0.03))],
    ),
    (6, [Some((16.24, 1.80)), Some((2.25, 0.69)), None]),
    (
        7,
        [Some((2.12, 0.08)), Some((2.15, 0.06)), Some((1.27, 0.03))],
    ),
    (
        8,
        [Some((7.67, 0.81)), Some((2.16, 0.06)), Some((1.09, 0.03))],
    ),
    (
        9,
        [Some((7.35, 0.16)), Some((2.04, 0.09)), Some((2.98, 0.05))],
    ),
    (
        10,
        [Some((3.30, 0.40)), Some((1.39, 0.10)), Some((0.63, 0.03))],
    ),
    (
        11,
        [Some((0.92, 0.06)), Some((1.28, 0.06)), Some((0.60, 0.02))],
    ),
    (
        12,
        [Some((15.05, 0.43)), Some((12.96, 0.09)), Some((1.35, 0.03))],
    ),
    (13, [Some((6.53, 1.31)), Some((6.12, 0.63)), None]),
    (
        15,
        [Some((0.48, 0.01)), Some((1.57, 0.04)), Some((0.43, 0.01))],
    ),
    (
        16,
        [
            Some((42.02, 0.67)),
            Some((16.46, 0.27)),
            Some((23.09, 0.36)),
        ],
    ),
    (17, [Some((46.34, 0.81)), None, None]),
    (
        19,
        [Some((1.05, 0.02)), Some((1.46, 0.05)), Some((1.73, 0.02))],
    ),
    (
        20,
        [Some((5.63, 0.54)), Some((1.36, 0.04)), Some((0.67, 0.02))],
    ),
    (
        21,
        [Some((4.91, 0.06)), Some((2.48, 0.03)), Some((2.50, 0.03))],
    ),
    (
        22,
        [Some((6.85, 0.12)), Some((18.31, 0.18)), Some((1.55, 0.04))],
    ),
    (
        24,
        [Some((1.66, 0.10)), Some((24.41, 0.24)), Some((0.59, 0.05))],
    ),
    (
        25,
        [Some((3.88, 0.22)), Some((1.63, 0.14)), Some((1.15, 0.05))],
    ),
    (
        26,
        [Some((3.12, 0.13)), Some((1.91, 0.11)), Some((0.96, 0.03))],
    ),
    (
        27,
        [Some((4.08, 0.17)), Some((1.53, 0.13)), Some((0.54, 0.04))],
    ),
    (
        28,
        [Some((1.96, 0.08)), Some((1.49, 0.06)), Some((0.94, 0.04))],
    ),
];

/// The three methods of thesis tables 5.3 and 5.4.
pub const THESIS_METHODS: [&str; 3] = ["smsm", "wsac", "wsac-ge"];

fn opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(v) => format!("{v:.digits$}"),
        None => "—".to_string(),
    }
}

fn pct(v: f64) -> String {
    format!("{:.1} %", 100.0 * v)
}

/// Table 5.3, ours: per wall, mean |Δr| (mm) and mean |Δα| (°) of SMSM, WSAC and
/// WSAC-GE (those that ran), "—" where never found.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::table_5_3(&r).rows.is_empty());
/// ```
pub fn table_5_3(results: &Results) -> Table {
    let ms: Vec<&MethodResult> = THESIS_METHODS
        .iter()
        .filter_map(|n| results.method(n))
        .collect();
    let mut headers = vec!["wall".to_string()];
    for m in &ms {
        let d = display_name(&m.name);
        headers.push(format!("{d} abs Δr [mm]"));
        headers.push(format!("{d} abs Δα [°]"));
    }
    let mut rows = Vec::new();
    if let Some(first) = ms.first() {
        for (k, w) in first.per_wall.iter().enumerate() {
            let mut row = vec![w.label.to_string()];
            for m in &ms {
                let pw = m.per_wall.get(k);
                row.push(opt(pw.and_then(|p| p.mean_abs_dr_mm), 2));
                row.push(opt(pw.and_then(|p| p.mean_abs_da_deg), 2));
            }
            rows.push(row);
        }
    }
    Table {
        caption: format!(
            "Table 5.3 (ours, {}): mean abs errors per wall",
            results.world
        ),
        headers,
        rows,
    }
}

/// Thesis table 5.3, as published (the thesis's own world).
///
/// ```
/// assert_eq!(glm_eval::report::thesis_table_5_3().rows.len(), 26);
/// ```
pub fn thesis_table_5_3() -> Table {
    let mut headers = vec!["wall".to_string()];
    for n in THESIS_METHODS {
        let d = display_name(n);
        headers.push(format!("{d} abs Δr [mm]"));
        headers.push(format!("{d} abs Δα [°]"));
    }
    let rows = THESIS_5_3
        .iter()
        .map(|(label, v)| {
            let mut row = vec![label.to_string()];
            for c in v {
                row.push(opt(c.map(|c| c.0), 2));
                row.push(opt(c.map(|c| c.1), 2));
            }
            row
        })
        .collect();
    Table {
        caption: "Table 5.3 (thesis, its own synthetic world)".into(),
        headers,
        rows,
    }
}

/// Table 5.4: our rows beside the thesis's published rows.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert_eq!(glm_eval::report::table_5_4(&r).rows.len(), 3); // thesis rows only
/// ```
pub fn table_5_4(results: &Results) -> Table {
    let headers = [
        "algorithm",
        "source",
        "max time [ms]",
        "lines associated",
        "mean abs Δr [mm]",
        "mean abs Δα [°]",
        "assertiveness",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    for t in THESIS_5_4 {
        if let Some(m) = results.method(t.name) {
            rows.push(vec![
                display_name(t.name),
                "ours".into(),
                format!("{:.2}", m.max_ms),
                m.lines_associated.to_string(),
                opt(m.mean_abs_dr_mm, 2),
                opt(m.mean_abs_da_deg, 4),
                pct(m.assertiveness),
            ]);
        }
        rows.push(vec![
            display_name(t.name),
            "thesis".into(),
            format!("{:.1}", t.max_ms),
            t.lines_associated.to_string(),
            format!("{:.2}", t.mean_abs_dr_mm),
            format!("{:.4}", t.mean_abs_da_deg),
            pct(t.assertiveness),
        ]);
    }
    Table {
        caption: format!(
            "Table 5.4: summary, ours ({}, {} scans) beside the thesis's",
            results.world, results.scans
        ),
        headers,
        rows,
    }
}

/// Table 3.1, ours, every method that ran: mean time, lines, σ_Δr, σ_Δα,
/// assertiveness, and (beyond the thesis) recall and F1.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::table_3_1(&r).rows.is_empty());
/// ```
pub fn table_3_1(results: &Results) -> Table {
    let headers = [
        "algorithm",
        "mean time [ms]",
        "median [ms]",
        "lines",
        "σ_Δr [cm]",
        "σ_Δα [°]",
        "assertiveness",
        "recall",
        "F1",
        "mean abs Δr [mm]",
        "mean abs Δα [°]",
    ]
    .map(String::from)
    .to_vec();
    let rows = results
        .methods
        .iter()
        .map(|m| {
            vec![
                display_name(&m.name),
                format!("{:.3}", m.mean_ms),
                format!("{:.3}", m.median_ms),
                m.lines_total.to_string(),
                opt(m.sigma_dr_cm, 2),
                opt(m.sigma_da_deg, 2),
                pct(m.assertiveness),
                pct(m.recall),
                format!("{:.3}", m.f1),
                opt(m.mean_abs_dr_mm, 2),
                opt(m.mean_abs_da_deg, 3),
            ]
        })
        .collect();
    Table {
        caption: format!(
            "Table 3.1 (ours, {}, {} scans): every method",
            results.world, results.scans
        ),
        headers,
        rows,
    }
}

/// The WSAC-GE ablations of issue 5 (thesis §4.5–4.6): each variant that ran, the
/// switches that differ (read from the extractor's own options), and its scores.
/// WSAC is listed first for reference when it ran.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::ablation_table(&r).rows.is_empty());
/// ```
pub fn ablation_table(results: &Results) -> Table {
    use glm_extract::{Hypotheses, WsacGe};
    let headers = [
        "variant",
        "hypotheses",
        "segment penalty",
        "similar-line rejection",
        "lines",
        "assertiveness",
        "recall",
        "F1",
        "mean abs Δr [mm]",
        "mean abs Δα [°]",
        "median time [ms]",
    ]
    .map(String::from)
    .to_vec();
    let variants = [
        ("wsac", None),
        ("wsac-ge", Some(WsacGe::default())),
        ("wsac-ge/window", Some(WsacGe::window_ablation())),
        ("wsac-ge/no-penalty", Some(WsacGe::no_penalty_ablation())),
        ("wsac-ge/no-similar", Some(WsacGe::no_similar_ablation())),
    ];
    let on = |b: bool| if b { "on" } else { "off" }.to_string();
    let mut rows = Vec::new();
    for (name, ge) in &variants {
        let Some(m) = results.method(name) else {
            continue;
        };
        let (hyp, penalty, similar) = match ge {
            None => (
                "sliding window (alg. 9)".to_string(),
                "—".into(),
                "—".into(),
            ),
            Some(ge) => {
                let o = ge.options();
                let hyp = match o.hypotheses {
                    Hypotheses::Points { sigma_k } => format!("points, σ_k = {sigma_k}"),
                    Hypotheses::Window { window, .. } => {
                        format!("static window, t_l = {window}")
                    }
                };
                (hyp, on(o.penalty), on(o.reject_similar))
            }
        };
        rows.push(vec![
            display_name(name),
            hyp,
            penalty,
            similar,
            m.lines_total.to_string(),
            pct(m.assertiveness),
            pct(m.recall),
            format!("{:.3}", m.f1),
            opt(m.mean_abs_dr_mm, 2),
            opt(m.mean_abs_da_deg, 3),
            format!("{:.3}", m.median_ms),
        ]);
    }
    Table {
        caption: format!(
            "Ablations of WSAC-GE ({}, {} scans, seed {})",
            results.world, results.scans, results.seed
        ),
        headers,
        rows,
    }
}

/// Why [`replace_marked`] refused a document.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MarkerError {
    /// A marker line is missing, repeated, or the end comes before the begin.
    #[error("expected one line `{begin}` followed later by one line `{end}`")]
    Markers {
        /// The begin marker looked for.
        begin: String,
        /// The end marker looked for.
        end: String,
    },
}

/// Replaces what lies between the lines `<!-- glm-eval:NAME:begin -->` and
/// `<!-- glm-eval:NAME:end -->` of a Markdown document with `body` (markers kept), so
/// a hand-written page (e.g. docs/algorithms.md) can hold a generated table.
///
/// ```
/// use glm_eval::report::replace_marked;
/// let doc = "intro\n<!-- glm-eval:t:begin -->\nold\n<!-- glm-eval:t:end -->\nend\n";
/// let new = replace_marked(doc, "t", "new\n").unwrap();
/// assert_eq!(new, "intro\n<!-- glm-eval:t:begin -->\nnew\n<!-- glm-eval:t:end -->\nend\n");
/// assert!(replace_marked("no markers", "t", "x").is_err());
/// ```
pub fn replace_marked(doc: &str, name: &str, body: &str) -> Result<String, MarkerError> {
    let begin = format!("<!-- glm-eval:{name}:begin -->");
    let end = format!("<!-- glm-eval:{name}:end -->");
    let err = || MarkerError::Markers {
        begin: begin.clone(),
        end: end.clone(),
    };
    let find_line = |m: &str| -> Result<(usize, usize), MarkerError> {
        let mut found = None;
        let mut at = 0;
        for line in doc.split_inclusive('\n') {
            if line.trim_end() == m {
                if found.is_some() {
                    return Err(err());
                }
                found = Some((at, at + line.len()));
            }
            at += line.len();
        }
        found.ok_or_else(err)
    };
    let (_, b_end) = find_line(&begin)?;
    let (e_start, _) = find_line(&end)?;
    if e_start < b_end {
        return Err(err());
    }
    let mut out = String::with_capacity(doc.len() + body.len());
    out.push_str(&doc[..b_end]);
    out.push_str(body);
    if !body.is_empty() && !body.ends_with('\n') {
        out.push('\n');
    }
    out.push_str(&doc[e_start..]);
    Ok(out)
}

/// Thesis table 3.1 as published (adapted from Nguyen et al. 2005; their data).
///
/// ```
/// assert_eq!(glm_eval::report::thesis_table_3_1().rows.len(), 9);
/// ```
pub fn thesis_table_3_1() -> Table {
    let headers = [
        "algorithm",
        "speed [ms]",
        "lines",
        "σ_Δr [cm]",
        "σ_Δα [°]",
        "assertiveness",
    ]
    .map(String::from)
    .to_vec();
    let rows = THESIS_3_1
        .iter()
        .map(|t| {
            vec![
                display_name(t.name),
                format!("{}", t.ms),
                t.lines.to_string(),
                format!("{:.2}", t.sigma_dr_cm),
                format!("{:.2}", t.sigma_da_deg),
                pct(t.assertiveness),
            ]
        })
        .collect();
    Table {
        caption: "Table 3.1 (thesis, adapted from Nguyen et al. 2005, their data)".into(),
        headers,
        rows,
    }
}

/// The goals of issue 6 for WSAC and WSAC-GE (thesis table 5.4 figures), each with our
/// value and whether it is met; rows whose methods did not run are left out.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::targets_table(&r).rows.is_empty());
/// ```
pub fn targets_table(results: &Results) -> Table {
    let (smsm, wsac, ge) = (
        results.method("smsm"),
        results.method("wsac"),
        results.method("wsac-ge"),
    );
    let mut rows = Vec::new();
    let mut row = |goal: &str, ours: String, met: Option<bool>| {
        if let Some(m) = met {
            rows.push(vec![
                goal.to_string(),
                ours,
                if m { "yes" } else { "no" }.to_string(),
            ]);
        }
    };
    let dr = |m: &MethodResult| m.mean_abs_dr_mm.unwrap_or(f64::INFINITY);
    let da = |m: &MethodResult| m.mean_abs_da_deg.unwrap_or(f64::INFINITY);
    if let Some(g) = ge {
        row(
            "WSAC-GE mean abs Δr ≤ 4.12 mm",
            opt(g.mean_abs_dr_mm, 2) + " mm",
            Some(dr(g) <= 4.12),
        );
        row(
            "WSAC-GE mean abs Δα ≤ 0.13°",
            opt(g.mean_abs_da_deg, 4) + "°",
            Some(da(g) <= 0.13),
        );
        row(
            "WSAC-GE assertiveness ≥ 94.8 %",
            pct(g.assertiveness),
            Some(g.assertiveness >= 0.948),
        );
    }
    if let Some(w) = wsac {
        row(
            "WSAC assertiveness ≥ 99.2 %",
            pct(w.assertiveness),
            Some(w.assertiveness >= 0.992),
        );
    }
    if let Some(s) = smsm {
        for m in [wsac, ge].into_iter().flatten() {
            let d = display_name(&m.name);
            row(
                &format!("{d} mean abs Δr < SMSM's"),
                format!(
                    "{} vs {} mm",
                    opt(m.mean_abs_dr_mm, 2),
                    opt(s.mean_abs_dr_mm, 2)
                ),
                Some(dr(m) < dr(s)),
            );
            row(
                &format!("{d} assertiveness > SMSM's"),
                format!("{} vs {}", pct(m.assertiveness), pct(s.assertiveness)),
                Some(m.assertiveness > s.assertiveness),
            );
        }
    }
    Table {
        caption: "Goals of issue 6 (thesis table 5.4 figures) on this run".into(),
        headers: ["goal", "ours", "met"].map(String::from).to_vec(),
        rows,
    }
}

/// The text shown on the terminal after a run: tables 5.3, 5.4 and 3.1.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::terminal_tables(&r).contains("Table 5.4"));
/// ```
pub fn terminal_tables(results: &Results) -> String {
    let mut s = String::new();
    if THESIS_METHODS.iter().any(|n| results.method(n).is_some()) {
        s += &table_5_3(results).to_markdown();
        s += "\n";
    }
    s += &table_5_4(results).to_markdown();
    s += "\n";
    s += &table_3_1(results).to_markdown();
    s += "\n";
    s += &thesis_table_3_1().to_markdown();
    let t = targets_table(results);
    if !t.rows.is_empty() {
        s += "\n";
        s += &t.to_markdown();
    }
    s
}

/// A figure of the report: file name (relative to the report) and SVG text.
///
/// ```
/// let f = glm_eval::report::Figure { file: "eval-x.svg".into(), caption: "x".into(), svg: "<svg/>".into() };
/// assert_eq!(f.file, "eval-x.svg");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name, e.g. `eval-fig53.svg`.
    pub file: String,
    /// Caption (plain text).
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// Facts about a run that the report states besides the results.
///
/// ```
/// let m = glm_eval::report::RunInfo::default();
/// assert_eq!(m.threads, 0);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunInfo {
    /// The command that produced the report.
    pub command: String,
    /// Worker threads used (timings were taken with that many extractors running at
    /// once).
    pub threads: usize,
    /// Wall-clock time of the whole run (s).
    pub run_seconds: f64,
    /// A note on the machine (cores, load) printed with the timing remark.
    pub machine: String,
    /// Extra Markdown sections (e.g. the parameters of every method), appended in order.
    pub sections: Vec<(String, String)>,
}

/// The Markdown report: how it was made, tables, figures (linked as `figure_dir/file`)
/// and the extra sections.
///
/// ```
/// use glm_eval::report::{RunInfo, report_markdown};
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let md = report_markdown(&r, &RunInfo::default(), &[], "");
/// assert!(md.contains("seed 1"));
/// ```
pub fn report_markdown(
    results: &Results,
    info: &RunInfo,
    figures: &[Figure],
    figure_dir: &str,
) -> String {
    let mut s = String::from("# GLM line extraction benchmark (glm-eval)\n\n");
    if !info.command.is_empty() {
        s += &format!("Generated by `{}`.\n\n", info.command);
    }
    s += &format!(
        "World: {}; {} scans; seed {}; {} worker thread(s); whole run {:.1} s.\n\n",
        results.world, results.scans, results.seed, info.threads, info.run_seconds
    );
    s += &format!(
        "Timings are wall-clock times of the extract call alone, per scan, measured with \
         {} extractor call(s) running at once on this machine; they are comparable \
         between methods of this run, not with the thesis's Celeron 1.1 GHz.\n\n",
        info.threads
    );
    if !info.machine.is_empty() {
        s += &format!("Machine: {}.\n\n", info.machine);
    }
    s += "Correspondence rule (SPEC §4): each wall is moved into the sensor frame with the \
          true pose; an extracted line corresponds to the most similar wall among those \
          with abs Δα ≤ 5°, abs Δr ≤ 10 cm whose segment overlaps the extracted segment \
          (projected onto the wall line) by ≥ 50 % of its length. Assertiveness = \
          n_s / n_t (= precision); a wall is visible in a scan when ≥ 10 case-C readings \
          hit it over ≥ 20 cm; recall = detected visible walls / visible walls.\n\n";
    s += "## Table 5.4 — summary\n\n";
    s += &table_5_4(results).to_markdown();
    let t = targets_table(results);
    if !t.rows.is_empty() {
        s += "\n";
        s += &t.to_markdown();
    }
    s += "\n## Table 3.1 — every method\n\n";
    s += &table_3_1(results).to_markdown();
    s += "\n";
    s += &thesis_table_3_1().to_markdown();
    let ab = ablation_table(results);
    if ab.rows.len() > 1 {
        s += "\n## Ablations of WSAC-GE\n\n";
        s += &ab.to_markdown();
    }
    s += "\n## Table 5.3 — per wall\n\n";
    s += &table_5_3(results).to_markdown();
    s += "\n";
    s += &thesis_table_5_3().to_markdown();
    if !figures.is_empty() {
        s += "\n## Figures\n\n";
        for f in figures {
            let path = if figure_dir.is_empty() {
                f.file.clone()
            } else {
                format!("{}/{}", figure_dir.trim_end_matches('/'), f.file)
            };
            s += &format!("![{}]({})\n\n*{}*\n\n", f.caption, path, f.caption);
        }
    }
    for (title, body) in &info.sections {
        s += &format!("\n## {title}\n\n{body}\n");
    }
    s
}

/// The self-contained HTML report: the same content as [`report_markdown`], with the
/// figures inline.
///
/// ```
/// use glm_eval::report::{Figure, RunInfo, report_html};
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let f = Figure { file: "a.svg".into(), caption: "c".into(), svg: "<svg></svg>".into() };
/// let html = report_html(&r, &RunInfo::default(), &[f]);
/// assert!(html.contains("<svg></svg>") && html.starts_with("<!DOCTYPE html>"));
/// ```
pub fn report_html(results: &Results, info: &RunInfo, figures: &[Figure]) -> String {
    let mut s = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>GLM line extraction benchmark</title><style>\
         body{font-family:sans-serif;max-width:80em;margin:1em auto;padding:0 1em}\
         table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;\
         padding:2px 6px;text-align:right}th{background:#eee}caption{font-weight:bold;\
         text-align:left;padding:4px 0}figure{margin:1em 0}pre{white-space:pre-wrap}\
         </style></head><body>\n<h1>GLM line extraction benchmark (glm-eval)</h1>\n",
    );
    if !info.command.is_empty() {
        s += &format!(
            "<p>Generated by <code>{}</code>.</p>\n",
            escape(&info.command)
        );
    }
    s += &format!(
        "<p>World: {}; {} scans; seed {}; {} worker thread(s); whole run {:.1} s. \
         Timings: wall-clock time of the extract call alone per scan. {}</p>\n",
        escape(&results.world),
        results.scans,
        results.seed,
        info.threads,
        info.run_seconds,
        escape(&info.machine)
    );
    s += "<h2>Table 5.4 — summary</h2>\n";
    s += &table_5_4(results).to_html();
    s += &targets_table(results).to_html();
    s += "<h2>Table 3.1 — every method</h2>\n";
    s += &table_3_1(results).to_html();
    s += &thesis_table_3_1().to_html();
    let ab = ablation_table(results);
    if ab.rows.len() > 1 {
        s += "<h2>Ablations of WSAC-GE</h2>\n";
        s += &ab.to_html();
    }
    s += "<h2>Table 5.3 — per wall</h2>\n";
    s += &table_5_3(results).to_html();
    s += &thesis_table_5_3().to_html();
    if !figures.is_empty() {
        s += "<h2>Figures</h2>\n";
        for f in figures {
            s += &format!(
                "<figure>{}<figcaption>{}</figcaption></figure>\n",
                f.svg,
                escape(&f.caption)
            );
        }
    }
    for (title, body) in &info.sections {
        s += &format!("<h2>{}</h2>\n<pre>{}</pre>\n", escape(title), escape(body));
    }
    s += "</body></html>\n";
    s
}

/// Writes `text` to `path` atomically through glm-io's [`glm_io::AtomicFile`] (a
/// temporary file in the same directory, synced, then renamed; removed on error),
/// creating the directory first. Every file glm-eval writes goes through it.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("glm-eval-doc-write-{}", std::process::id()));
/// let path = dir.join("sub").join("out.md");
/// glm_eval::report::write_atomic(&path, "# hi\n").unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "# hi\n");
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub fn write_atomic(path: &std::path::Path, text: &str) -> Result<(), crate::EvalError> {
    use std::io::Write;
    let fail = |p: &std::path::Path, reason: String| crate::EvalError::Write {
        path: p.to_path_buf(),
        reason,
    };
    // glm-io's error already names the file: keep only its cause.
    let cause = |e: glm_io::WriteError| match e {
        glm_io::WriteError::Io { source, .. } => source.to_string(),
        other => other.to_string(),
    };
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e.to_string()))?;
    let mut f = glm_io::AtomicFile::create(path).map_err(|e| fail(path, cause(e)))?;
    f.write_all(text.as_bytes())
        .map_err(|e| fail(path, e.to_string()))?;
    f.commit().map_err(|e| fail(path, cause(e)))?;
    Ok(())
}
