//! Our tables of a run: 5.3, 5.4 (beside the thesis's rows), 3.1, the WSAC-GE
//! ablations and the thesis targets (SPEC §4).
use super::table::{Table, display_name, opt, pct};
use super::thesis::{THESIS_5_4, THESIS_METHODS, thesis_table_3_1};
use crate::{MethodResult, Results};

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

/// The thesis targets for WSAC and WSAC-GE (thesis table 5.4 figures), each with our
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
        caption: "Thesis targets (table 5.4 figures) on this run".into(),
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
