//! The error budget of an extractor's |Δr| and |Δα| on the simulator (SPEC §4 scoring,
//! SPEC §3 laser model), against oracle fits that know which readings hit which wall.
//!
//! For every line the SPEC §4 rule associates with a wall, the line's Δr, Δα are set
//! beside those of oracle fits on the readings that truly hit that wall (glm-sim's
//! per-beam truth: case C and the hit label):
//! - `support TLS` / `support WTLS`: the line's own support, restricted to those
//!   readings (so the same extent of the wall), by TLS and by the weighted TLS of the
//!   laser's error model (noise N(0, σ_r²) along the beam, so a perpendicular
//!   residual of standard deviation σ_r·|cos β| at incidence β: weights 1/cos²β);
//! - `wall TLS` / `wall WTLS`: every such reading of the scan (the whole visible
//!   wall, which the line may cover only in part);
//! - `CRLB`: √(2/π)·σ of the weighted fit on the support's true readings, from its
//!   Fisher information (the mean |Δr| an unbiased estimator cannot beat on average,
//!   given those readings).
//!
//! It then splits the extractor's error by points, segment length, range and
//! incidence, and counts support readings that are not case-C readings of the wall.
//! Tuning seeds only (99, 2024, 12345) unless told otherwise.
//!
//! ```text
//! cargo run --release -p glm-eval --example wsac_ge_error_budget -- [METHOD] [SEEDS] [VARIANT]
//! cargo run --release -p glm-eval --example wsac_ge_error_budget -- wsac-ge 99,2024,12345
//! ```
//! METHOD is a registry name; it runs with its values of fixtures/tuned.json.
use glm_eval::{Dataset, TUNED_JSON, TunedFile, dataset_from_simulation, tuned_extractor};
use glm_fit::{Line, Point2, fit_wtls};
use rayon::prelude::*;

/// One associated line and its oracles.
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    dr: f64,
    da: f64,
    n: usize,
    len: f64,
    range: f64,
    incidence_deg: f64,
    /// Support readings that are not case-C readings of the associated wall.
    foreign: usize,
    /// Case-C readings of the wall in the scan.
    wall_n: usize,
    /// Readings of the fit (the union of the pieces sharing it).
    fit_n: usize,
    sup_tls: (f64, f64),
    sup_wtls: (f64, f64),
    wall_tls: (f64, f64),
    wall_wtls: (f64, f64),
    crlb_r: f64,
    crlb_a: f64,
    /// Whether the oracle fits exist (at least two true readings).
    ok: bool,
}

fn diff(data: &Dataset, line: &Line, wall: &Line) -> (f64, f64) {
    let d = data.scorer().options().similarity.difference(line, wall);
    (d.d_r.abs(), d.d_alpha.abs())
}

/// Weights 1/cos²β of the laser's error model for points seen from the origin, β the
/// angle between the beam and the normal `n` of the true wall.
fn model_weights(pts: &[Point2], n: (f64, f64)) -> Vec<f64> {
    pts.iter()
        .map(|p| {
            let rho = (p.x * p.x + p.y * p.y).sqrt().max(1e-9);
            let c = ((p.x * n.0 + p.y * n.1) / rho).abs().max(0.05);
            1.0 / (c * c)
        })
        .collect()
}

/// √(2/π)·σ of r and α of the weighted fit (per-point σ_r·|cos β|) on `pts` about the
/// true wall `wall`: the inverse of the Fisher information of (α, r).
fn crlb(pts: &[Point2], wall: &Line, sigma_r: f64) -> (f64, f64) {
    let n = wall.normal();
    let w = model_weights(pts, (n.x, n.y));
    let (mut s0, mut s1, mut s2) = (0.0, 0.0, 0.0);
    for (p, wi) in pts.iter().zip(&w) {
        let t = wall.coordinate(p);
        s0 += wi;
        s1 += wi * t;
        s2 += wi * t * t;
    }
    let det = s0 * s2 - s1 * s1;
    let var_r = s2 / det * sigma_r * sigma_r;
    let var_a = s0 / det * sigma_r * sigma_r;
    let k = (2.0 / std::f64::consts::PI).sqrt();
    (k * var_r.sqrt(), k * var_a.sqrt())
}

/// `method` with its tuned values, and for WSAC-GE with the refinement changes of
/// `variant` (comma-separated: `along-beam`, `isotropic`, `grow-ends`, `max-r-std=M`,
/// `max-alpha-std-deg=D`).
fn extractor(method: &str, variant: &str) -> Box<dyn glm_extract::Extractor> {
    let tuned = TunedFile::from_json(TUNED_JSON).unwrap();
    let t = tuned.method(method).expect("method in tuned.json");
    if variant.is_empty() {
        return tuned_extractor(t).unwrap();
    }
    let apply = |c: &mut glm_extract::WsacCommon| {
        for v in variant.split(',') {
            match v {
                "along-beam" => c.refine.along_beam = true,
                "isotropic" => c.refine.along_beam = false,
                "grow-ends" => c.grow_ends = true,
                _ => match v.split_once('=') {
                    Some(("max-r-std", x)) => c.max_r_std = x.parse().unwrap(),
                    Some(("max-alpha-std-deg", x)) => {
                        c.max_alpha_std = x.parse::<f64>().unwrap().to_radians()
                    }
                    _ => panic!("unknown variant {v}"),
                },
            }
        }
    };
    match method {
        "wsac-ge" => {
            let d = glm_extract::WsacGeOptions::default();
            let mut o = glm_extract::WsacGeOptions {
                max_failures: t.parameters[1].chosen.round() as usize,
                common: glm_extract::WsacCommon {
                    sigma: t.parameters[0].chosen,
                    ..d.common
                },
                ..d
            };
            apply(&mut o.common);
            Box::new(glm_extract::WsacGe::named("wsac-ge", o).unwrap())
        }
        "wsac" => {
            let d = glm_extract::WsacOptions::default();
            let mut o = glm_extract::WsacOptions {
                band: t.parameters[0].chosen,
                common: glm_extract::WsacCommon {
                    sigma: t.parameters[1].chosen,
                    ..d.common
                },
                ..d
            };
            apply(&mut o.common);
            Box::new(glm_extract::Wsac::named("wsac", o).unwrap())
        }
        _ => panic!("variants are of wsac and wsac-ge"),
    }
}

fn rows_of_seed(method: &str, variant: &str, seed: u64) -> Vec<Row> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, seed).unwrap();
    let data = dataset_from_simulation(
        "benchmark",
        &b.world,
        &sim,
        Default::default(),
        Default::default(),
    )
    .unwrap();
    let ex = extractor(method, variant);
    // The main job's own scoring of this seed (F1, assertiveness, means).
    let m = glm_eval::run_method(ex.as_ref(), &data, seed, &|| {}).result;
    eprintln!(
        "seed {seed}: F1 {:.4}, assertiveness {:.2} %, recall {:.2} %, mean abs Δr {:.3} mm, mean abs Δα {:.4}°, segments associated {}, lines associated {}",
        m.f1,
        100.0 * m.assertiveness,
        100.0 * m.recall,
        m.mean_abs_dr_mm.unwrap_or(f64::NAN),
        m.mean_abs_da_deg.unwrap_or(f64::NAN),
        m.segments_associated,
        m.lines_associated
    );
    let sigma_r = b.laser.sigma;
    // Walls on one infinite line (e.g. both sides of a doorway) are one line to a fit.
    let walls_w = data.scorer().walls();
    let collinear: std::collections::HashMap<u32, Vec<u32>> = walls_w
        .iter()
        .map(|w| {
            let same = walls_w
                .iter()
                .filter(|v| {
                    let d = data
                        .scorer()
                        .options()
                        .similarity
                        .difference(w.segment().line(), v.segment().line());
                    d.d_alpha.abs() < 1e-6 && d.d_r.abs() < 1e-6
                })
                .map(|v| v.label())
                .collect();
            (w.label(), same)
        })
        .collect();
    (0..data.cases().len())
        .into_par_iter()
        .flat_map_iter(|i| {
            let case = &data.cases()[i];
            let map = glm_eval::extract_case(ex.as_ref(), &data, seed, i).unwrap();
            let walls = data.scorer().walls_in_sensor(case.world_from_sensor());
            let scan = case.scan();
            let beams = case.beams();
            let mut out = Vec::new();
            for (k, l) in map.lines().iter().enumerate() {
                let Some((label, d, _)) = data.scorer().correspond(&walls, &l.segment) else {
                    continue;
                };
                let wall = *walls
                    .iter()
                    .find(|w| w.label() == label)
                    .unwrap()
                    .segment()
                    .line();
                let sup = map.support(k);
                // The readings the line was fitted on: the supports of every entry
                // sharing its fit (the pieces of one line share a `line_id` and,
                // when the shared fit held for them, its parameters).
                let mut fitted: Vec<usize> = map
                    .lines()
                    .iter()
                    .enumerate()
                    .filter(|(_, m)| {
                        m.line_id == l.line_id
                            && m.line.alpha() == l.line.alpha()
                            && m.line.r() == l.line.r()
                    })
                    .flat_map(|(j, _)| map.support(j).iter().copied())
                    .collect();
                fitted.sort_unstable();
                let group = &collinear[&label];
                let is_true =
                    |j: usize| beams[j].case_c && beams[j].hit.is_some_and(|h| group.contains(&h));
                let sup_true: Vec<Point2> = fitted
                    .iter()
                    .filter(|&&j| is_true(j))
                    .map(|&j| scan.point(j))
                    .collect();
                let wall_pts: Vec<Point2> = scan
                    .valid_indices()
                    .iter()
                    .filter(|&&j| is_true(j))
                    .map(|&j| scan.point(j))
                    .collect();
                let c = sup.iter().fold((0.0, 0.0), |a, &j| {
                    let p = scan.point(j);
                    (a.0 + p.x, a.1 + p.y)
                });
                let c = (c.0 / sup.len() as f64, c.1 / sup.len() as f64);
                let range = (c.0 * c.0 + c.1 * c.1).sqrt();
                let nrm = wall.normal();
                let inc = ((c.0 * nrm.x + c.1 * nrm.y) / range).abs().min(1.0).acos();
                let mut row = Row {
                    dr: d.d_r.abs(),
                    da: d.d_alpha.abs(),
                    n: sup.len(),
                    len: l.segment.length(),
                    range,
                    incidence_deg: inc.to_degrees(),
                    foreign: fitted.len() - sup_true.len(),
                    fit_n: fitted.len(),
                    wall_n: wall_pts.len(),
                    ..Default::default()
                };
                let fit = |pts: &[Point2], weighted: bool| {
                    let w = weighted.then(|| model_weights(pts, (nrm.x, nrm.y)));
                    fit_wtls(pts, w.as_deref())
                        .ok()
                        .map(|f| diff(&data, &f.line, &wall))
                };
                if let (Some(a), Some(b), Some(c2), Some(d2)) = (
                    fit(&sup_true, false),
                    fit(&sup_true, true),
                    fit(&wall_pts, false),
                    fit(&wall_pts, true),
                ) {
                    row.sup_tls = a;
                    row.sup_wtls = b;
                    row.wall_tls = c2;
                    row.wall_wtls = d2;
                    let (cr, ca) = crlb(&sup_true, &wall, sigma_r);
                    row.crlb_r = cr;
                    row.crlb_a = ca;
                    row.ok = true;
                }
                out.push(row);
            }
            out
        })
        .collect()
}

fn mean(rows: &[&Row], f: impl Fn(&Row) -> f64) -> f64 {
    rows.iter().map(|r| f(r)).sum::<f64>() / rows.len().max(1) as f64
}

/// A named bin of rows.
type Bin = (&'static str, Box<dyn Fn(&Row) -> bool>);

fn table(title: &str, rows: &[Row], bins: &[Bin]) {
    println!("\n**{title}**\n");
    println!(
        "| bin | lines | share of Σ abs Δr | extracted abs Δr [mm] | support WTLS | wall WTLS | CRLB | extracted abs Δα [°] | support WTLS | wall WTLS | CRLB | foreign readings / line |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let ok: Vec<&Row> = rows.iter().filter(|r| r.ok).collect();
    let total: f64 = ok.iter().map(|r| r.dr).sum();
    for (name, pred) in bins {
        let b: Vec<&Row> = ok.iter().copied().filter(|r| pred(r)).collect();
        if b.is_empty() {
            continue;
        }
        println!(
            "| {name} | {} | {:.1} % | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} |",
            b.len(),
            100.0 * b.iter().map(|r| r.dr).sum::<f64>() / total,
            1e3 * mean(&b, |r| r.dr),
            1e3 * mean(&b, |r| r.sup_wtls.0),
            1e3 * mean(&b, |r| r.wall_wtls.0),
            1e3 * mean(&b, |r| r.crlb_r),
            mean(&b, |r| r.da).to_degrees(),
            mean(&b, |r| r.sup_wtls.1).to_degrees(),
            mean(&b, |r| r.wall_wtls.1).to_degrees(),
            mean(&b, |r| r.crlb_a).to_degrees(),
            mean(&b, |r| r.foreign as f64),
        );
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let method = args.next().unwrap_or_else(|| "wsac-ge".to_string());
    let seeds: Vec<u64> = args
        .next()
        .map(|s| s.split(',').map(|v| v.parse().unwrap()).collect())
        .unwrap_or_else(|| glm_eval::TUNING_SEEDS.to_vec());
    let variant = args.next().unwrap_or_default();
    println!("# Error budget of {method} (tuned) {variant}, seeds {seeds:?}\n");
    println!(
        "| seed | lines | extracted abs Δr [mm] | support TLS | support WTLS | wall TLS | wall WTLS | CRLB | extracted abs Δα [°] | support TLS | support WTLS | wall TLS | wall WTLS | CRLB |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut all = Vec::new();
    for &seed in &seeds {
        let rows = rows_of_seed(&method, &variant, seed);
        let ok: Vec<&Row> = rows.iter().filter(|r| r.ok).collect();
        let mm = |f: &dyn Fn(&Row) -> f64| 1e3 * mean(&ok, f);
        let deg = |f: &dyn Fn(&Row) -> f64| mean(&ok, f).to_degrees();
        println!(
            "| {seed} | {} (of {}) | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
            ok.len(),
            rows.len(),
            mm(&|r| r.dr),
            mm(&|r| r.sup_tls.0),
            mm(&|r| r.sup_wtls.0),
            mm(&|r| r.wall_tls.0),
            mm(&|r| r.wall_wtls.0),
            mm(&|r| r.crlb_r),
            deg(&|r| r.da),
            deg(&|r| r.sup_tls.1),
            deg(&|r| r.sup_wtls.1),
            deg(&|r| r.wall_tls.1),
            deg(&|r| r.wall_wtls.1),
            deg(&|r| r.crlb_a),
        );
        all.extend(rows);
    }
    let by = |edges: &[f64], unit: &'static str, f: fn(&Row) -> f64| -> Vec<Bin> {
        let mut v: Vec<Bin> = Vec::new();
        for w in 0..=edges.len() {
            let lo = if w == 0 {
                f64::NEG_INFINITY
            } else {
                edges[w - 1]
            };
            let hi = edges.get(w).copied().unwrap_or(f64::INFINITY);
            let name: &'static str = Box::leak(
                match (w, edges.get(w)) {
                    (0, _) => format!("< {hi} {unit}"),
                    (_, None) => format!("≥ {lo} {unit}"),
                    _ => format!("{lo}–{hi} {unit}"),
                }
                .into_boxed_str(),
            );
            v.push((name, Box::new(move |r: &Row| f(r) >= lo && f(r) < hi)));
        }
        v
    };
    table(
        "By support points",
        &all,
        &by(&[10.0, 20.0, 40.0, 80.0], "points", |r| r.n as f64),
    );
    table(
        "By segment length",
        &all,
        &by(&[0.3, 1.0, 3.0], "m", |r| r.len),
    );
    table(
        "By range of the support's centroid",
        &all,
        &by(&[2.0, 4.0, 8.0], "m", |r| r.range),
    );
    table(
        "By incidence at the centroid",
        &all,
        &by(&[30.0, 50.0, 70.0], "°", |r| r.incidence_deg),
    );
    table(
        "By foreign readings in the support",
        &all,
        &by(&[1.0, 2.0, 4.0], "readings", |r| r.foreign as f64),
    );
    table(
        "By share of the wall's readings in the support",
        &all,
        &by(&[0.5, 0.9], "", |r| {
            (r.fit_n - r.foreign) as f64 / r.wall_n.max(1) as f64
        }),
    );
}
