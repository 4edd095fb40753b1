//! Joint refinement of the keyframe poses and the map lines (SPEC §5's global line
//! map, §1.1's line covariance; thesis §6.2: each line's uncertainty used to improve
//! both the global map and the robot's localisation).
//!
//! The pose graph's edges constrain keyframes pairwise; a wall seen from many
//! keyframes constrains all of them at once. Here the fused map's confirmed lines
//! become landmarks `(α, r)` in the world, and every observation that fused into one
//! is a factor between its keyframe's pose `(x, y, θ)` and the landmark: the line
//! predicted in the keyframe's frame, `α̂ = α − θ`, `r̂ = r − x cos α − y sin α`,
//! against the observed `(α, r)` with the extractor's covariance, through the same
//! Dynamic Covariance Scaling kernel as the loop edges (a wrong association yields).
//! The graph's edges enter with their final robust weights. Poses and landmarks are
//! solved together by sparse Levenberg–Marquardt (faer's sparse Cholesky), the first
//! keyframe fixed; the observations are then re-associated on the refined poses and
//! the problem solved again (`rounds`). Each landmark's covariance is its marginal,
//! the 2×2 block of the inverse of the final information matrix.
use crate::fused::{FusedLineMap, FusedOptions};
use crate::graph::{GraphError, PoseGraph, kernel, linearise};
use crate::options::{OptionsError, at_least, positive};
use faer::Side;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use glm_extract::LineMap;
use glm_fit::{Matrix2, Pose2, wrap_angle};
use nalgebra::{DMatrix, DVector};

/// Options of [`refine_with_lines`].
///
/// ```
/// let o = glm_slam::LandmarkOptions::default();
/// assert_eq!(o.rounds, 2);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandmarkOptions {
    /// How observations are associated with map lines.
    pub fused: FusedOptions,
    /// Landmarks are the map lines with at least this many observations. Default 2.
    pub min_observations: usize,
    /// Φ of the observations' kernel (a χ² with 2 degrees of freedom). Default 5.99
    /// (its 95 % quantile).
    pub phi: f64,
    /// Multiplies the extractor's line covariances (a line fitted on the same
    /// readings as the registration step is not independent of the pose edges).
    /// Default 1.
    pub observation_scale: f64,
    /// A map line's observations form one landmark only while consecutive ones are
    /// at most this many keyframes apart; a wall seen again after a longer gap is
    /// a new landmark (the loop edges, not an association made on drifted poses,
    /// tie a revisit to the first visit). Default `usize::MAX`: one landmark per map
    /// line (on intel and the simulator's tuning seeds no gap helped).
    pub max_keyframe_gap: usize,
    /// Association and solve rounds. Default 2.
    pub rounds: usize,
    /// Levenberg–Marquardt iterations per round at most. Default 20.
    pub iterations: usize,
    /// A round ends when the cost decreases by less than this fraction. Default 1e-6.
    pub tolerance: f64,
}

impl Default for LandmarkOptions {
    fn default() -> Self {
        LandmarkOptions {
            fused: FusedOptions::default(),
            min_observations: 2,
            phi: 5.99,
            observation_scale: 1.0,
            max_keyframe_gap: usize::MAX,
            rounds: 2,
            iterations: 20,
            tolerance: 1e-6,
        }
    }
}

impl LandmarkOptions {
    /// Checks the association options, at least two observations per landmark, one
    /// round and one iteration, and `phi`, `observation_scale` and `tolerance`
    /// positive.
    ///
    /// ```
    /// let o = glm_slam::LandmarkOptions { min_observations: 1, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "min_observations");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.fused.validate().map_err(|e| e.within("fused"))?;
        at_least("min_observations", self.min_observations, 2)?;
        positive("phi", self.phi)?;
        positive("observation_scale", self.observation_scale)?;
        at_least("max_keyframe_gap", self.max_keyframe_gap, 1)?;
        at_least("rounds", self.rounds, 1)?;
        at_least("iterations", self.iterations, 1)?;
        positive("tolerance", self.tolerance)
    }
}

/// What [`refine_with_lines`] returns.
#[derive(Debug, Clone)]
pub struct LandmarkRefinement {
    /// The refined `world_from_keyframe` of every graph node.
    pub poses: Vec<Pose2>,
    /// The map fused on the refined poses; each landmark's line and covariance are
    /// the joint solution's (the others, seen too rarely, as fused).
    pub map: FusedLineMap,
    /// Landmarks in the last round.
    pub landmarks: usize,
    /// Observation factors in the last round.
    pub observations: usize,
    /// Of which the kernel weighs below one half.
    pub observations_down_weighted: usize,
    /// Levenberg–Marquardt iterations over every round.
    pub iterations: usize,
}

/// One observation factor: keyframe, landmark, observed line (scan frame) and its
/// information.
struct Factor {
    node: usize,
    landmark: usize,
    alpha: f64,
    r: f64,
    information: Matrix2,
}

/// Refines `graph`'s poses together with the lines the keyframes observe
/// (`lines[k]` is node `k`'s line map); see the module docs.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::{Point2, Pose2};
/// use glm_slam::{EdgeKind, LandmarkOptions, PoseGraph, refine_with_lines};
/// use nalgebra::Matrix3;
/// // Two keyframes 1 m apart see a wall at x = 3 (world); the edge says 1.05 m, the
/// // wall (two confident observations) says 1 m.
/// let wall = |x0: f64| {
///     let pts: Vec<Point2> = (0..60).map(|i| Point2::new(3.0 - x0, -1.5 + 0.05 * i as f64)).collect();
///     let scan = Scan::from_points(&pts).unwrap();
///     let mut m = LineMap::new();
///     m.push_fitted(&scan, 0..60, 0.02).unwrap();
///     m
/// };
/// let mut g = PoseGraph::new();
/// g.add_node(Pose2::identity());
/// g.add_node(Pose2::new(1.05, 0.0, 0.0));
/// let weak = Matrix3::from_diagonal(&nalgebra::Vector3::new(1e2, 1e2, 1e4));
/// g.add_edge(0, 1, Pose2::new(1.05, 0.0, 0.0), weak, EdgeKind::Sequential).unwrap();
/// let r = refine_with_lines(&g, &[&wall(0.0), &wall(1.0)], &LandmarkOptions::default()).unwrap();
/// assert!((r.poses[1].x() - 1.0).abs() < 0.01, "{}", r.poses[1].x());
/// assert_eq!(r.landmarks, 1);
/// ```
pub fn refine_with_lines(
    graph: &PoseGraph,
    lines: &[&LineMap],
    options: &LandmarkOptions,
) -> Result<LandmarkRefinement, GraphError> {
    options
        .validate()
        .map_err(|_| GraphError::Invalid { what: "options" })?;
    if lines.len() != graph.len() {
        return Err(GraphError::Invalid {
            what: "line maps (one per node)",
        });
    }
    if graph.poses().iter().any(|p| !p.is_finite()) {
        return Err(GraphError::Invalid { what: "pose" });
    }
    let mut poses = graph.poses().to_vec();
    let mut out = LandmarkRefinement {
        poses: Vec::new(),
        map: FusedLineMap::new(options.fused)
            .map_err(|_| GraphError::Invalid { what: "options" })?,
        landmarks: 0,
        observations: 0,
        observations_down_weighted: 0,
        iterations: 0,
    };
    for _ in 0..options.rounds {
        let map = fuse(&poses, lines, options)?;
        let (mut marks, ids, factors) = landmarks(&map, lines, options);
        let mut p = Problem {
            graph,
            factors,
            phi: options.phi,
        };
        let (its, covs) = p.solve(&mut poses, &mut marks, options)?;
        out.iterations += its;
        out.landmarks = marks.len();
        out.observations = p.factors.len();
        out.observations_down_weighted = p
            .factors
            .iter()
            .filter(|f| p.observation(&poses, &marks, f).1 < 0.5)
            .count();
        out.map = estimates(map, &ids, &marks, &covs);
    }
    out.poses = poses;
    Ok(out)
}

/// `map` with each landmark's line and marginal covariance; the landmarks of one
/// map line (runs split at gaps) combined in information form, their angles taken
/// next to the first's.
fn estimates(
    mut map: FusedLineMap,
    ids: &[usize],
    marks: &[(f64, f64)],
    covs: &[Matrix2],
) -> FusedLineMap {
    let mut k = 0;
    while k < ids.len() {
        let mut end = k + 1;
        while end < ids.len() && ids[end] == ids[k] {
            end += 1;
        }
        let a0 = marks[k].0;
        let (mut info, mut eta) = (Matrix2::zeros(), nalgebra::Vector2::zeros());
        for l in k..end {
            let da = wrap_angle(marks[l].0 - a0);
            // Runs of one map line share its representation (same initial estimate).
            if let Some(w) = covs[l].try_inverse() {
                info += w;
                eta += w * nalgebra::Vector2::new(da, marks[l].1);
            }
        }
        if let Some(c) = info.try_inverse() {
            let x = c * eta;
            map.set_estimate(ids[k], a0 + x[0], x[1], c);
        }
        k = end;
    }
    map
}

fn fuse(
    poses: &[Pose2],
    lines: &[&LineMap],
    options: &LandmarkOptions,
) -> Result<FusedLineMap, GraphError> {
    let mut map =
        FusedLineMap::new(options.fused).map_err(|_| GraphError::Invalid { what: "options" })?;
    for (p, l) in poses.iter().zip(lines) {
        map.add(p, l);
    }
    Ok(map)
}

/// The landmarks (initial `(α, r)` from the fused map), the map line each belongs
/// to, and the observation factors. A map line's observations are split into runs at
/// gaps longer than `max_keyframe_gap` (members are in keyframe order).
fn landmarks(
    map: &FusedLineMap,
    lines: &[&LineMap],
    options: &LandmarkOptions,
) -> (Vec<(f64, f64)>, Vec<usize>, Vec<Factor>) {
    let (mut marks, mut ids, mut factors) = (Vec::new(), Vec::new(), Vec::new());
    for (k, fl) in map.lines().iter().enumerate() {
        let mut run_start = 0;
        for end in 1..=fl.members.len() {
            let split = end == fl.members.len()
                || fl.members[end].0 - fl.members[end - 1].0 > options.max_keyframe_gap;
            if !split {
                continue;
            }
            let run = &fl.members[run_start..end];
            run_start = end;
            if run.len() < options.min_observations {
                continue;
            }
            let l = marks.len();
            let start = factors.len();
            for &(node, entry) in run {
                let ml = &lines[node].lines()[entry];
                let Some(information) = (ml.covariance * options.observation_scale).try_inverse()
                else {
                    continue;
                };
                factors.push(Factor {
                    node,
                    landmark: l,
                    alpha: ml.line.alpha(),
                    r: ml.line.r(),
                    information,
                });
            }
            if factors.len() - start < options.min_observations {
                factors.truncate(start);
                continue;
            }
            marks.push((fl.line.alpha(), fl.line.r()));
            ids.push(k);
        }
    }
    (marks, ids, factors)
}

/// The least-squares problem of one round.
struct Problem<'a> {
    graph: &'a PoseGraph,
    factors: Vec<Factor>,
    phi: f64,
}

/// A factor's residual and its Jacobian blocks `(first unknown, columns)`.
struct Linear {
    e: DVector<f64>,
    information: DMatrix<f64>,
    blocks: Vec<(Option<usize>, DMatrix<f64>)>,
}

impl Problem<'_> {
    /// The observation's residual (predicted minus observed, the observation taken in
    /// the representation nearest the prediction), its information (flipped with it),
    /// and the Jacobians in the pose and in the landmark.
    fn observation_linear(
        &self,
        poses: &[Pose2],
        marks: &[(f64, f64)],
        f: &Factor,
    ) -> (
        nalgebra::Vector2<f64>,
        Matrix2,
        nalgebra::Matrix2x3<f64>,
        Matrix2,
    ) {
        let p = &poses[f.node];
        let (a, r) = marks[f.landmark];
        let (s, c) = a.sin_cos();
        let ap = a - p.theta();
        let rp = r - p.x() * c - p.y() * s;
        let (mut ao, mut ro, mut info) = (f.alpha, f.r, f.information);
        if wrap_angle(ao - ap).abs() > std::f64::consts::FRAC_PI_2 {
            ao += std::f64::consts::PI;
            ro = -ro;
            info = Matrix2::new(info[(0, 0)], -info[(0, 1)], -info[(1, 0)], info[(1, 1)]);
        }
        let e = nalgebra::Vector2::new(wrap_angle(ap - ao), rp - ro);
        let jp = nalgebra::Matrix2x3::new(0.0, 0.0, -1.0, -c, -s, 0.0);
        let jl = Matrix2::new(1.0, 0.0, p.x() * s - p.y() * c, 1.0);
        (e, info, jp, jl)
    }

    /// The observation's robust cost and weight.
    fn observation(&self, poses: &[Pose2], marks: &[(f64, f64)], f: &Factor) -> (f64, f64) {
        let (e, info, _, _) = self.observation_linear(poses, marks, f);
        kernel((e.transpose() * info * e)[(0, 0)], self.phi)
    }

    fn cost(&self, poses: &[Pose2], marks: &[(f64, f64)]) -> f64 {
        let mut total = 0.0;
        for ed in self.graph.edges() {
            let (e, _, _) = linearise(&poses[ed.from], &poses[ed.to], &ed.measurement);
            total += ed.weight * (e.transpose() * ed.information * e)[(0, 0)];
        }
        for f in &self.factors {
            total += self.observation(poses, marks, f).0;
        }
        total
    }

    /// Every factor linearised, with its weight folded into the information.
    fn linearise_all(&self, poses: &[Pose2], marks: &[(f64, f64)], n: usize) -> Vec<Linear> {
        let node = |i: usize| i.checked_sub(1).map(|k| 3 * k);
        let mut out = Vec::with_capacity(self.graph.edges().len() + self.factors.len());
        for ed in self.graph.edges() {
            let (e, a, b) = linearise(&poses[ed.from], &poses[ed.to], &ed.measurement);
            out.push(Linear {
                e: DVector::from_column_slice(e.as_slice()),
                information: DMatrix::from_column_slice(3, 3, ed.information.as_slice())
                    * ed.weight,
                blocks: vec![
                    (
                        node(ed.from),
                        DMatrix::from_column_slice(3, 3, a.as_slice()),
                    ),
                    (node(ed.to), DMatrix::from_column_slice(3, 3, b.as_slice())),
                ],
            });
        }
        for f in &self.factors {
            let (e, info, jp, jl) = self.observation_linear(poses, marks, f);
            let (_, w) = kernel((e.transpose() * info * e)[(0, 0)], self.phi);
            out.push(Linear {
                e: DVector::from_column_slice(e.as_slice()),
                information: DMatrix::from_column_slice(2, 2, info.as_slice()) * w,
                blocks: vec![
                    (
                        node(f.node),
                        DMatrix::from_column_slice(2, 3, jp.as_slice()),
                    ),
                    (
                        Some(3 * (n - 1) + 2 * f.landmark),
                        DMatrix::from_column_slice(2, 2, jl.as_slice()),
                    ),
                ],
            });
        }
        out
    }

    /// Levenberg–Marquardt over poses (all but the first) and landmarks; returns
    /// the iterations and each landmark's marginal covariance.
    fn solve(
        &mut self,
        poses: &mut [Pose2],
        marks: &mut [(f64, f64)],
        o: &LandmarkOptions,
    ) -> Result<(usize, Vec<Matrix2>), GraphError> {
        let n = poses.len();
        let dim = 3 * (n - 1) + 2 * marks.len();
        if dim == 0 {
            return Ok((0, Vec::new()));
        }
        let mut sys = Normal::new(dim);
        let mut cost = self.cost(poses, marks);
        let mut lambda = 1e-6;
        let mut its = 0;
        let (mut tp, mut tm) = (poses.to_vec(), marks.to_vec());
        for _ in 0..o.iterations {
            its += 1;
            sys.assemble(&self.linearise_all(poses, marks, n));
            let mut improved = false;
            for _ in 0..8 {
                let d = sys.solve(lambda)?;
                for (i, p) in poses.iter().enumerate().skip(1) {
                    let k = 3 * (i - 1);
                    tp[i] = Pose2::new(p.x() + d[k], p.y() + d[k + 1], p.theta() + d[k + 2]);
                }
                tp[0] = poses[0];
                for (l, m) in marks.iter().enumerate() {
                    let k = 3 * (n - 1) + 2 * l;
                    tm[l] = (m.0 + d[k], m.1 + d[k + 1]);
                }
                let c = self.cost(&tp, &tm);
                if c.is_finite() && c <= cost {
                    let gain = (cost - c) / cost.max(1e-300);
                    poses.copy_from_slice(&tp);
                    marks.copy_from_slice(&tm);
                    cost = c;
                    lambda = (lambda / 10.0).max(1e-12);
                    improved = gain > o.tolerance;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        sys.assemble(&self.linearise_all(poses, marks, n));
        let covs = sys.marginals(3 * (n - 1), marks.len())?;
        Ok((its, covs))
    }
}

/// Sparse normal equations `H Δ = −b` (lower triangle), the pattern analysed once.
struct Normal {
    dim: usize,
    triplets: Vec<Triplet<usize, usize, f64>>,
    diagonal: Vec<f64>,
    b: Vec<f64>,
    symbolic: Option<SymbolicLlt<usize>>,
}

impl Normal {
    fn new(dim: usize) -> Normal {
        Normal {
            dim,
            triplets: Vec::new(),
            diagonal: vec![0.0; dim],
            b: vec![0.0; dim],
            symbolic: None,
        }
    }

    fn assemble(&mut self, factors: &[Linear]) {
        self.triplets.clear();
        self.b.fill(0.0);
        self.diagonal.fill(0.0);
        for f in factors {
            for (si, ji) in &f.blocks {
                let Some(si) = *si else { continue };
                let jt_om = ji.transpose() * &f.information;
                let g = &jt_om * &f.e;
                for (r, v) in g.iter().enumerate() {
                    self.b[si + r] += v;
                }
                for (sj, jj) in &f.blocks {
                    let Some(sj) = *sj else { continue };
                    if sj > si {
                        continue;
                    }
                    let h = &jt_om * jj;
                    for r in 0..h.nrows() {
                        for c in 0..h.ncols() {
                            let (row, col) = (si + r, sj + c);
                            if row >= col {
                                self.triplets.push(Triplet::new(row, col, h[(r, c)]));
                                if row == col {
                                    self.diagonal[row] += h[(r, c)];
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    fn factor(&mut self, lambda: f64) -> Result<Llt<usize, f64>, GraphError> {
        let base = self.triplets.len();
        for (k, &d) in self.diagonal.iter().enumerate() {
            // Damping plus a tiny floor keeps weakly constrained directions solvable.
            self.triplets
                .push(Triplet::new(k, k, lambda * d + 1e-9 * (1.0 + d)));
        }
        let h =
            SparseColMat::<usize, f64>::try_new_from_triplets(self.dim, self.dim, &self.triplets)
                .map_err(|_| GraphError::Singular);
        self.triplets.truncate(base);
        let h = h?;
        if self.symbolic.is_none() {
            self.symbolic = Some(
                SymbolicLlt::try_new(h.symbolic(), Side::Lower)
                    .map_err(|_| GraphError::Singular)?,
            );
        }
        let symbolic = self.symbolic.clone().ok_or(GraphError::Singular)?;
        Llt::try_new_with_symbolic(symbolic, h.as_ref(), Side::Lower)
            .map_err(|_| GraphError::Singular)
    }

    fn solve(&mut self, lambda: f64) -> Result<Vec<f64>, GraphError> {
        let llt = self.factor(lambda)?;
        let mut rhs = faer::Mat::<f64>::from_fn(self.dim, 1, |i, _| -self.b[i]);
        use faer::linalg::solvers::SolveCore;
        llt.solve_in_place_with_conj(faer::Conj::No, rhs.as_mut());
        let out: Vec<f64> = (0..self.dim).map(|i| rhs[(i, 0)]).collect();
        if out.iter().any(|v| !v.is_finite()) {
            return Err(GraphError::Singular);
        }
        Ok(out)
    }

    /// The 2×2 diagonal blocks of `H⁻¹` for the `count` landmarks from `first`.
    fn marginals(&mut self, first: usize, count: usize) -> Result<Vec<Matrix2>, GraphError> {
        use faer::linalg::solvers::SolveCore;
        let llt = self.factor(0.0)?;
        let mut out = Vec::with_capacity(count);
        // Columns in chunks bound the right-hand side's memory.
        const CHUNK: usize = 64;
        for start in (0..count).step_by(CHUNK) {
            let m = CHUNK.min(count - start);
            let mut rhs = faer::Mat::<f64>::zeros(self.dim, 2 * m);
            for k in 0..2 * m {
                rhs[(first + 2 * start + k, k)] = 1.0;
            }
            llt.solve_in_place_with_conj(faer::Conj::No, rhs.as_mut());
            for l in 0..m {
                let (row, col) = (first + 2 * (start + l), 2 * l);
                let c = Matrix2::new(
                    rhs[(row, col)],
                    rhs[(row, col + 1)],
                    rhs[(row + 1, col)],
                    rhs[(row + 1, col + 1)],
                );
                if c.iter().any(|v| !v.is_finite()) {
                    return Err(GraphError::Singular);
                }
                out.push((c + c.transpose()) * 0.5);
            }
        }
        Ok(out)
    }
}
