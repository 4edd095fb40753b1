//! The thesis's published figures (tables 3.1, 5.3, 5.4, as restated in SPEC §4) and
//! their tables.
use super::table::{Table, opt, pct, thesis_name};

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

/// Thesis table 5.3, as published (the thesis's own world).
///
/// ```
/// assert_eq!(glm_eval::report::thesis_table_5_3().rows.len(), 26);
/// ```
pub fn thesis_table_5_3() -> Table {
    let mut headers = vec!["wall".to_string()];
    for n in THESIS_METHODS {
        let d = thesis_name(n);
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
                thesis_name(t.name),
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
