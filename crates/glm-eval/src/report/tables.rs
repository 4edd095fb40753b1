//! Our tables of a run: 5.3, 5.4 (beside the thesis's rows), 3.1, the WSAC-GE
//! ablations and the thesis targets (SPEC §4).
use super::table::{Table, display_name, opt, pct, thesis_name};
use super::thesis::{THESIS_5_4, THESIS_METHODS, thesis_table_3_1};
use crate::{MethodResult, OverSeeds, Results};

/// The methods of tables 5.3 and 5.4, ours: the thesis's three and the literal
/// (`…/thesis`) configurations of WSAC and WSAC-GE, in that order.
pub const OUR_5_4_METHODS: [&str; 5] = ["smsm", "wsac", "wsac/thesis", "wsac-ge", "wsac-ge/thesis"];

/// Table 5.3, ours: per wall, mean |Δr| (mm) and mean |Δα| (°) of the methods of
/// [`OUR_5_4_METHODS`] that ran, "—" where never found.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::table_5_3(&r).rows.is_empty());
/// ```
pub fn table_5_3(results: &Results) -> Table {
    table_5_3_with(results, &[])
}

/// Table 5.3 with, for the short walls of `short` (summed over seeds, see
/// [`crate::short_walls`]), the scans that see each and that determine it, and per
/// method found / seen · found / determined.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::table_5_3_with(&r, &[]).rows.is_empty());
/// ```
pub fn table_5_3_with(results: &Results, short: &[crate::ShortWall]) -> Table {
    let ms: Vec<&MethodResult> = OUR_5_4_METHODS
        .iter()
        .filter_map(|n| results.method(n))
        .collect();
    let mut headers = vec!["wall".to_string()];
    for m in &ms {
        let d = display_name(&m.name);
        headers.push(format!("{d} abs Δr [mm]"));
        headers.push(format!("{d} abs Δα [°]"));
    }
    if !short.is_empty() {
        headers.push("short wall: scans seeing / determining it".into());
        for m in &ms {
            headers.push(format!(
                "{} short wall found / seen · found / determined",
                display_name(&m.name)
            ));
        }
    }
    let frac = |a: usize, b: usize| {
        if b > 0 {
            pct(a as f64 / b as f64)
        } else {
            "—".into()
        }
    };
    let mut rows = Vec::new();
    if let Some(first) = ms.first() {
        for (k, w) in first.per_wall.iter().enumerate() {
            let mut row = vec![w.label.to_string()];
            for m in &ms {
                let pw = m.per_wall.get(k);
                row.push(opt(pw.and_then(|p| p.mean_abs_dr_mm), 2));
                row.push(opt(pw.and_then(|p| p.mean_abs_da_deg), 2));
            }
            if !short.is_empty() {
                match short.iter().find(|s| s.label == w.label) {
                    Some(s) => {
                        row.push(format!("{} / {}", s.seen, s.determined));
                        for m in &ms {
                            row.push(match s.methods.iter().find(|f| f.method == m.name) {
                                Some(f) => format!(
                                    "{} · {}",
                                    frac(f.found_seen, s.seen),
                                    frac(f.found_determined, s.determined)
                                ),
                                None => "—".into(),
                            });
                        }
                    }
                    None => row.extend(std::iter::repeat_n(String::new(), ms.len() + 1)),
                }
            }
            rows.push(row);
        }
    }
    Table {
        caption: format!(
            "Table 5.3 (ours, {}, seed {}): mean abs errors per wall",
            results.world, results.seed
        ),
        headers,
        rows,
    }
}

fn spread(s: &Option<crate::Spread>, digits: usize) -> String {
    s.map_or("—".into(), |s| s.show(digits, 1.0))
}

fn seeds_note(o: &OverSeeds) -> String {
    match o.seeds.as_slice() {
        [s] => format!("seed {s}"),
        s => format!(
            "mean ± sd over {} seeds {}",
            s.len(),
            s.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Table 5.4: our rows beside the thesis's published rows.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert_eq!(glm_eval::report::table_5_4(&r).rows.len(), 3); // thesis rows only
/// ```
pub fn table_5_4(results: &Results) -> Table {
    table_5_4_over(&OverSeeds::from_results(
        std::slice::from_ref(results),
        vec![],
    ))
}

/// Table 5.4 over seeds: each figure of ours is the mean ± sd over the seeds.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let o = glm_eval::OverSeeds::from_results(&[r], vec![]);
/// assert_eq!(glm_eval::report::table_5_4_over(&o).rows.len(), 3);
/// ```
pub fn table_5_4_over(o: &OverSeeds) -> Table {
    let headers = [
        "algorithm",
        "source",
        "max time [ms]",
        "lines associated",
        "segments associated",
        "mean abs Δr [mm]",
        "mean abs Δα [°]",
        "assertiveness [%]",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = Vec::new();
    for t in THESIS_5_4 {
        for name in [t.name.to_string(), format!("{}/thesis", t.name)] {
            if let Some(m) = o.method(&name) {
                rows.push(vec![
                    display_name(&name),
                    "ours".into(),
                    m.max_ms.show(2, 1.0),
                    m.lines_associated.show(0, 1.0),
                    m.segments_associated.show(0, 1.0),
                    spread(&m.mean_abs_dr_mm, 2),
                    spread(&m.mean_abs_da_deg, 4),
                    m.assertiveness.show(1, 100.0),
                ]);
            }
        }
        rows.push(vec![
            thesis_name(t.name),
            "thesis (published)".into(),
            format!("{:.1}", t.max_ms),
            t.lines_associated.to_string(),
            "—".into(),
            format!("{:.2}", t.mean_abs_dr_mm),
            format!("{:.4}", t.mean_abs_da_deg),
            format!("{:.1}", 100.0 * t.assertiveness),
        ]);
    }
    Table {
        caption: format!(
            "Table 5.4: summary, ours ({}, {} scans, {}) beside the thesis's",
            o.world,
            o.scans,
            seeds_note(o)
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
    table_3_1_over(&OverSeeds::from_results(
        std::slice::from_ref(results),
        vec![],
    ))
}

/// Table 3.1 over seeds: each figure is the mean ± sd over the seeds.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let o = glm_eval::OverSeeds::from_results(&[r], vec![]);
/// assert!(glm_eval::report::table_3_1_over(&o).rows.is_empty());
/// ```
pub fn table_3_1_over(o: &OverSeeds) -> Table {
    let headers = [
        "algorithm",
        "mean time [ms]",
        "median [ms]",
        "segments",
        "σ_Δr [cm]",
        "σ_Δα [°]",
        "assertiveness [%]",
        "recall [%]",
        "F1",
        "mean abs Δr [mm]",
        "mean abs Δα [°]",
    ]
    .map(String::from)
    .to_vec();
    let rows = o
        .methods
        .iter()
        .map(|m| {
            vec![
                display_name(&m.name),
                m.mean_ms.show(3, 1.0),
                m.median_ms.show(3, 1.0),
                m.lines_total.show(0, 1.0),
                spread(&m.sigma_dr_cm, 2),
                spread(&m.sigma_da_deg, 2),
                m.assertiveness.show(1, 100.0),
                m.recall.show(1, 100.0),
                m.f1.show(3, 1.0),
                spread(&m.mean_abs_dr_mm, 2),
                spread(&m.mean_abs_da_deg, 3),
            ]
        })
        .collect();
    Table {
        caption: format!(
            "Table 3.1 (ours, {}, {} scans, {}): every method",
            o.world,
            o.scans,
            seeds_note(o)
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
    targets_table_over(&OverSeeds::from_results(
        std::slice::from_ref(results),
        vec![],
    ))
}

/// The targets on the means over seeds, and whether WSAC-GE (GLM) is the best method
/// beyond one standard deviation (its mean ± sd clear of every other method's mean ±
/// sd; the WSAC-GE ablations are not competitors).
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let o = glm_eval::OverSeeds::from_results(&[r], vec![]);
/// assert!(glm_eval::report::targets_table_over(&o).rows.is_empty());
/// ```
pub fn targets_table_over(o: &OverSeeds) -> Table {
    use crate::{MethodSpread, Spread};
    let mut rows = Vec::new();
    let mut row = |goal: String, ours: String, met: bool| {
        rows.push(vec![goal, ours, if met { "yes" } else { "no" }.to_string()]);
    };
    let inf = Spread {
        mean: f64::INFINITY,
        sd: 0.0,
        n: 0,
    };
    let dr = |m: &MethodSpread| m.mean_abs_dr_mm.unwrap_or(inf);
    let da = |m: &MethodSpread| m.mean_abs_da_deg.unwrap_or(inf);
    for name in ["wsac-ge", "wsac-ge/thesis"] {
        let Some(g) = o.method(name) else { continue };
        let d = display_name(name);
        row(
            format!("{d} mean abs Δr ≤ 4.12 mm"),
            spread(&g.mean_abs_dr_mm, 2) + " mm",
            dr(g).mean <= 4.12,
        );
        row(
            format!("{d} mean abs Δα ≤ 0.13°"),
            spread(&g.mean_abs_da_deg, 4) + "°",
            da(g).mean <= 0.13,
        );
        row(
            format!("{d} assertiveness ≥ 94.8 %"),
            g.assertiveness.show(1, 100.0) + " %",
            g.assertiveness.mean >= 0.948,
        );
    }
    for name in ["wsac", "wsac/thesis"] {
        let Some(w) = o.method(name) else { continue };
        row(
            format!("{} assertiveness ≥ 99.2 %", display_name(name)),
            w.assertiveness.show(1, 100.0) + " %",
            w.assertiveness.mean >= 0.992,
        );
    }
    if let Some(s) = o.method("smsm") {
        for name in ["wsac", "wsac-ge"] {
            let Some(m) = o.method(name) else { continue };
            let d = display_name(name);
            row(
                format!("{d} mean abs Δr < SMSM's"),
                format!(
                    "{} vs {} mm",
                    spread(&m.mean_abs_dr_mm, 2),
                    spread(&s.mean_abs_dr_mm, 2)
                ),
                dr(m).mean < dr(s).mean,
            );
            row(
                format!("{d} assertiveness > SMSM's"),
                format!(
                    "{} vs {} %",
                    m.assertiveness.show(1, 100.0),
                    s.assertiveness.show(1, 100.0)
                ),
                m.assertiveness.mean > s.assertiveness.mean,
            );
        }
    }
    if let Some(g) = o.method("wsac-ge") {
        let others: Vec<&MethodSpread> = o
            .methods
            .iter()
            .filter(|m| m.name != "wsac-ge" && !is_ablation(&m.name))
            .collect();
        let beyond = |key: &dyn Fn(&MethodSpread) -> Spread, higher: bool| {
            let gs = key(g);
            let mut best: Option<(&MethodSpread, Spread)> = None;
            for m in &others {
                let s = key(m);
                let better = match best {
                    None => true,
                    Some((_, b)) => {
                        if higher {
                            s.mean > b.mean
                        } else {
                            s.mean < b.mean
                        }
                    }
                };
                if better {
                    best = Some((m, s));
                }
            }
            best.map(|(m, s)| {
                let met = if higher {
                    gs.mean - gs.sd > s.mean + s.sd
                } else {
                    gs.mean + gs.sd < s.mean - s.sd
                };
                (display_name(&m.name), s, gs, met)
            })
        };
        let f1 = |m: &MethodSpread| m.f1;
        type Key<'a> = &'a dyn Fn(&MethodSpread) -> Spread;
        let checks: [(&str, Key, bool, usize); 3] = [
            ("best F1", &f1, true, 3),
            ("lowest mean abs Δr", &dr, false, 2),
            ("lowest mean abs Δα", &da, false, 4),
        ];
        for (what, key, higher, digits) in checks {
            if let Some((other, s, gs, met)) = beyond(key, higher) {
                row(
                    format!("WSAC-GE, GLM {what} of all methods, beyond one sd"),
                    format!(
                        "{} vs {} ({other})",
                        gs.show(digits, 1.0),
                        s.show(digits, 1.0)
                    ),
                    met,
                );
            }
        }
    }
    Table {
        caption: format!(
            "Thesis targets (table 5.4 figures) on this run ({}, {})",
            o.world,
            seeds_note(o)
        ),
        headers: ["goal", "ours", "met"].map(String::from).to_vec(),
        rows,
    }
}

/// The WSAC-GE ablations (variants that switch one part off).
fn is_ablation(name: &str) -> bool {
    name.starts_with("wsac-ge/") && name != "wsac-ge/thesis"
}

/// The text shown on the terminal after a run: tables 5.3, 5.4 and 3.1.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// assert!(glm_eval::report::terminal_tables(&r).contains("Table 5.4"));
/// ```
pub fn terminal_tables(results: &Results) -> String {
    terminal_tables_over(
        results,
        &OverSeeds::from_results(std::slice::from_ref(results), vec![]),
    )
}

/// The terminal tables of a run over seeds: table 5.3 of `results` (one seed) with
/// the short walls of `o`, tables 5.4, 3.1 and the targets over the seeds of `o`.
pub fn terminal_tables_over(results: &Results, o: &OverSeeds) -> String {
    let mut s = String::new();
    if THESIS_METHODS.iter().any(|n| results.method(n).is_some()) {
        s += &table_5_3_with(results, &o.short_walls).to_markdown();
        s += "\n";
    }
    s += &table_5_4_over(o).to_markdown();
    s += "\n";
    s += &table_3_1_over(o).to_markdown();
    s += "\n";
    s += &thesis_table_3_1().to_markdown();
    let t = targets_table_over(o);
    if !t.rows.is_empty() {
        s += "\n";
        s += &t.to_markdown();
    }
    s
}
