//! A pose graph on SE(2) and its sparse Levenberg–Marquardt solver (SPEC §5; thesis
//! §6.2's future work): nodes are `world_from_keyframe` poses, edges are measured
//! relative poses `from_from_to` with their information (inverse covariance).
//!
//! The error of an edge is `e = t2v(Z⁻¹ · X_i⁻¹ · X_j)` (Grisetti et al. 2010, "A
//! tutorial on graph-based SLAM"); the normal equations `H Δ = −b` are assembled as a
//! sparse symmetric matrix and factorised by faer's sparse Cholesky. The first node
//! is held fixed (it defines the world frame).
//!
//! Loop edges go through a robust kernel, Dynamic Covariance Scaling (Agarwal et al.
//! 2013): the weight of an edge with `χ² = eᵀΩe` is `s² = min(1, 2Φ/(Φ+χ²))²`,
//! the IRLS weight of the bounded cost `ρ(χ²) = χ²` for `χ² ≤ Φ`, `3Φ − 4Φ²/(Φ+χ²)`
//! beyond. Φ is annealed from large (least squares) to its final value (graduated
//! non-convexity, Yang et al. 2020), so that consistent loops close the map first and
//! a loop inconsistent with the rest is switched off rather than bending it.
use crate::options::{OptionsError, at_least, positive};
use faer::Side;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use glm_fit::{Pose2, wrap_angle};
use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

/// What an edge measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeKind {
    /// Between consecutive keyframes (the registration chain); least squares.
    Sequential,
    /// A loop closure; through the robust kernel.
    Loop,
    /// An alignment of nearby keyframes added once the loops are closed
    /// ([`crate::DenseOptions`]); through the robust kernel like a loop.
    Dense,
}

/// A relative-pose measurement between two nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Index of the node the measurement is expressed in.
    pub from: usize,
    /// Index of the measured node.
    pub to: usize,
    /// The measured `from_from_to`.
    pub measurement: Pose2,
    /// Information (inverse covariance) of (x, y, θ) of the measurement.
    pub information: Matrix3<f64>,
    /// Sequential or loop.
    pub kind: EdgeKind,
    /// The robust weight of the edge at the last solution (1 for sequential edges;
    /// near 0 for a loop the rest of the graph contradicts).
    pub weight: f64,
}

/// Options of [`PoseGraph::optimise`].
///
/// ```
/// let o = glm_slam::GraphOptions::default();
/// assert_eq!(o.phi, 5.0);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraphOptions {
    /// Final Φ of the loop edges' kernel (a χ² with 3 degrees of freedom). Default 5.
    pub phi: f64,
    /// Starting Φ of the annealing (large: every loop at full weight). Default 10⁴.
    pub phi_start: f64,
    /// Φ is divided by this after each annealing stage. Default 4.
    pub phi_factor: f64,
    /// Levenberg–Marquardt iterations per stage at most. Default 10.
    pub iterations: usize,
    /// A stage ends when the cost decreases by less than this fraction. Default 1e-6.
    pub tolerance: f64,
    /// Sequential edges go through the kernel too (with Φ scaled by
    /// [`GraphOptions::sequential_phi_scale`]): a confident but wrong registration
    /// step then yields to the loops instead of bending the map around it; the
    /// edges' weights then differ from least squares even without loops. Default
    /// false (on intel: ATE 0.338 → 0.335 m, within noise).
    pub robust_sequential: bool,
    /// Φ of the sequential edges relative to the loops'. Default 1.
    pub sequential_phi_scale: f64,
}

impl Default for GraphOptions {
    fn default() -> Self {
        GraphOptions {
            phi: 5.0,
            phi_start: 1e4,
            phi_factor: 4.0,
            iterations: 10,
            tolerance: 1e-6,
            robust_sequential: false,
            sequential_phi_scale: 1.0,
        }
    }
}

impl GraphOptions {
    /// Checks `phi` positive, `phi_start` at least `phi`, `phi_factor` above 1, at
    /// least one iteration and `tolerance` positive.
    ///
    /// ```
    /// let o = glm_slam::GraphOptions { phi_factor: 1.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "phi_factor");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive("phi", self.phi)?;
        positive("phi_start", self.phi_start)?;
        if self.phi_start < self.phi {
            return Err(OptionsError::new("phi_start", "must be at least phi"));
        }
        if !(self.phi_factor.is_finite() && self.phi_factor > 1.0) {
            return Err(OptionsError::new(
                "phi_factor",
                "must be finite and above 1",
            ));
        }
        at_least("iterations", self.iterations, 1)?;
        positive("sequential_phi_scale", self.sequential_phi_scale)?;
        positive("tolerance", self.tolerance)
    }
}

/// Why a pose graph could not be built or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GraphError {
    /// An edge names a node the graph does not have, or a node itself.
    #[error("edge {from} → {to} names a missing node (graph has {nodes})")]
    BadEdge {
        /// The edge's `from`.
        from: usize,
        /// The edge's `to`.
        to: usize,
        /// Nodes in the graph.
        nodes: usize,
    },
    /// A pose, measurement or information is not finite, or an information matrix
    /// is not symmetric positive semi-definite.
    #[error("non-finite or invalid {what}")]
    Invalid {
        /// What.
        what: &'static str,
    },
    /// The normal equations are singular (a node no edge constrains).
    #[error("the normal equations are singular (unconstrained node?)")]
    Singular,
}

/// What [`PoseGraph::optimise`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveReport {
    /// Levenberg–Marquardt iterations run (over every stage).
    pub iterations: usize,
    /// Robust cost before (at the final Φ).
    pub initial_cost: f64,
    /// Robust cost after (at the final Φ).
    pub final_cost: f64,
}

/// A pose graph over keyframes (SE(2)).
///
/// ```
/// use glm_fit::Pose2;
/// use glm_slam::{EdgeKind, GraphOptions, PoseGraph};
/// use nalgebra::Matrix3;
/// // Three nodes on a line: 0 → 1 → 2 measured 1 m each, 0 → 2 measured 2.3 m.
/// let mut g = PoseGraph::new();
/// for x in [0.0, 1.0, 2.0] { g.add_node(Pose2::new(x, 0.0, 0.0)); }
/// let i = Matrix3::identity();
/// g.add_edge(0, 1, Pose2::new(1.0, 0.0, 0.0), i, EdgeKind::Sequential).unwrap();
/// g.add_edge(1, 2, Pose2::new(1.0, 0.0, 0.0), i, EdgeKind::Sequential).unwrap();
/// g.add_edge(0, 2, Pose2::new(2.3, 0.0, 0.0), i, EdgeKind::Sequential).unwrap();
/// g.optimise(&GraphOptions::default()).unwrap();
/// assert!((g.pose(1).x() - 1.1).abs() < 1e-9 && (g.pose(2).x() - 2.2).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Default)]
pub struct PoseGraph {
    poses: Vec<Pose2>,
    edges: Vec<Edge>,
}

/// The error of an edge and its Jacobians with respect to the two poses.
pub(crate) fn linearise(
    xi: &Pose2,
    xj: &Pose2,
    z: &Pose2,
) -> (Vector3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let (si, ci) = xi.theta().sin_cos();
    let (sz, cz) = z.theta().sin_cos();
    let (dx, dy) = (xj.x() - xi.x(), xj.y() - xi.y());
    // R_iᵀ (t_j − t_i) and its derivative in θ_i.
    let (ux, uy) = (ci * dx + si * dy, -si * dx + ci * dy);
    let (dux, duy) = (-si * dx + ci * dy, -ci * dx - si * dy);
    // e_t = R_zᵀ (u − t_z).
    let (vx, vy) = (ux - z.x(), uy - z.y());
    let e = Vector3::new(
        cz * vx + sz * vy,
        -sz * vx + cz * vy,
        wrap_angle(xj.theta() - xi.theta() - z.theta()),
    );
    // R_zᵀ R_iᵀ = R(−(θ_z + θ_i)).
    let (c, s) = (cz * ci - sz * si, sz * ci + cz * si);
    let rt = [[c, s], [-s, c]];
    let a = Matrix3::new(
        -rt[0][0],
        -rt[0][1],
        cz * dux + sz * duy,
        -rt[1][0],
        -rt[1][1],
        -sz * dux + cz * duy,
        0.0,
        0.0,
        -1.0,
    );
    let b = Matrix3::new(
        rt[0][0], rt[0][1], 0.0, rt[1][0], rt[1][1], 0.0, 0.0, 0.0, 1.0,
    );
    (e, a, b)
}

/// The DCS cost and IRLS weight of `chi2` at `phi`.
pub(crate) fn kernel(chi2: f64, phi: f64) -> (f64, f64) {
    if chi2 <= phi {
        (chi2, 1.0)
    } else {
        let s = 2.0 * phi / (phi + chi2);
        (3.0 * phi - 4.0 * phi * phi / (phi + chi2), s * s)
    }
}

impl PoseGraph {
    /// An empty graph.
    pub fn new() -> PoseGraph {
        PoseGraph::default()
    }

    /// Adds a node with its initial estimate; returns its index.
    pub fn add_node(&mut self, world_from_node: Pose2) -> usize {
        self.poses.push(world_from_node);
        self.poses.len() - 1
    }

    /// Adds an edge measuring `from_from_to` with `information`; returns its index.
    /// Bad node indices, non-finite values or an information that is not symmetric
    /// with a non-negative diagonal are errors.
    pub fn add_edge(
        &mut self,
        from: usize,
        to: usize,
        measurement: Pose2,
        information: Matrix3<f64>,
        kind: EdgeKind,
    ) -> Result<usize, GraphError> {
        let nodes = self.poses.len();
        if from >= nodes || to >= nodes || from == to {
            return Err(GraphError::BadEdge { from, to, nodes });
        }
        if !measurement.is_finite() {
            return Err(GraphError::Invalid {
                what: "measurement",
            });
        }
        let symmetric = (information - information.transpose()).abs().max()
            <= 1e-9 * information.abs().max().max(1e-300);
        if information.iter().any(|v| !v.is_finite())
            || !symmetric
            || (0..3).any(|i| information[(i, i)] < 0.0)
        {
            return Err(GraphError::Invalid {
                what: "information",
            });
        }
        self.edges.push(Edge {
            from,
            to,
            measurement,
            information,
            kind,
            weight: 1.0,
        });
        Ok(self.edges.len() - 1)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    /// True without nodes.
    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// The estimate of node `i` (`world_from_node`).
    pub fn pose(&self, i: usize) -> Pose2 {
        self.poses[i]
    }

    /// Every node's estimate.
    pub fn poses(&self) -> &[Pose2] {
        &self.poses
    }

    /// Sets the estimate of node `i` (e.g. a new initial guess).
    pub fn set_pose(&mut self, i: usize, world_from_node: Pose2) {
        self.poses[i] = world_from_node;
    }

    /// Every edge, in insertion order.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The χ² (`eᵀΩe`) of edge `k` at the current estimate.
    pub fn chi2(&self, k: usize) -> f64 {
        let ed = &self.edges[k];
        let (e, _, _) = linearise(&self.poses[ed.from], &self.poses[ed.to], &ed.measurement);
        (e.transpose() * ed.information * e)[(0, 0)]
    }

    /// The robust cost at `phi`, and each edge's weight.
    fn cost(
        &self,
        poses: &[Pose2],
        phi: f64,
        opts: &GraphOptions,
        weights: Option<&mut Vec<f64>>,
    ) -> f64 {
        let phi_sequential = opts
            .robust_sequential
            .then_some(phi * opts.sequential_phi_scale);
        let mut total = 0.0;
        let mut w = weights;
        if let Some(w) = w.as_deref_mut() {
            w.clear();
        }
        for ed in &self.edges {
            let (e, _, _) = linearise(&poses[ed.from], &poses[ed.to], &ed.measurement);
            let chi2 = (e.transpose() * ed.information * e)[(0, 0)];
            let (c, wt) = match ed.kind {
                EdgeKind::Sequential => match phi_sequential {
                    Some(p) => kernel(chi2, p),
                    None => (chi2, 1.0),
                },
                EdgeKind::Loop | EdgeKind::Dense => kernel(chi2, phi),
            };
            total += c;
            if let Some(w) = w.as_deref_mut() {
                w.push(wt);
            }
        }
        total
    }

    /// Minimises the robust cost over every node but the first by sparse
    /// Levenberg–Marquardt, annealing the loop kernel's Φ from
    /// [`GraphOptions::phi_start`] down to [`GraphOptions::phi`]; then records each
    /// edge's final weight.
    pub fn optimise(&mut self, opts: &GraphOptions) -> Result<SolveReport, GraphError> {
        opts.validate()
            .map_err(|_| GraphError::Invalid { what: "options" })?;
        if self.poses.iter().any(|p| !p.is_finite()) {
            return Err(GraphError::Invalid { what: "pose" });
        }
        let mut report = SolveReport {
            initial_cost: self.cost(&self.poses, opts.phi, opts, None),
            ..SolveReport::default()
        };
        let n = self.poses.len();
        if n < 2 || self.edges.is_empty() {
            report.final_cost = report.initial_cost;
            return Ok(report);
        }
        let has_loops = self.edges.iter().any(|e| e.kind != EdgeKind::Sequential);
        let mut phi = if has_loops { opts.phi_start } else { opts.phi };
        let mut solver = Solver::new(self, n)?;
        loop {
            report.iterations += self.stage(&mut solver, phi, opts)?;
            if phi <= opts.phi {
                break;
            }
            phi = (phi / opts.phi_factor).max(opts.phi);
        }
        let mut w = Vec::new();
        report.final_cost = self.cost(&self.poses, opts.phi, opts, Some(&mut w));
        for (ed, wt) in self.edges.iter_mut().zip(w) {
            ed.weight = wt;
        }
        Ok(report)
    }

    /// Levenberg–Marquardt at a fixed Φ; returns the iterations run.
    fn stage(
        &mut self,
        solver: &mut Solver,
        phi: f64,
        opts: &GraphOptions,
    ) -> Result<usize, GraphError> {
        let mut lambda = 1e-6;
        let mut cost = self.cost(&self.poses, phi, opts, None);
        let mut weights = Vec::new();
        let mut trial = self.poses.clone();
        for it in 1..=opts.iterations {
            self.cost(&self.poses, phi, opts, Some(&mut weights));
            solver.assemble(self, &weights);
            let mut improved = false;
            for _ in 0..8 {
                let delta = solver.solve(lambda)?;
                for (i, p) in self.poses.iter().enumerate().skip(1) {
                    let d = &delta[3 * (i - 1)..3 * i];
                    trial[i] = Pose2::new(p.x() + d[0], p.y() + d[1], p.theta() + d[2]);
                }
                trial[0] = self.poses[0];
                let c = self.cost(&trial, phi, opts, None);
                if c.is_finite() && c <= cost {
                    let gain = (cost - c) / cost.max(1e-300);
                    self.poses.copy_from_slice(&trial);
                    cost = c;
                    lambda = (lambda / 10.0).max(1e-12);
                    improved = gain > opts.tolerance;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                return Ok(it);
            }
        }
        Ok(opts.iterations)
    }
}

/// The sparse normal equations of a graph whose edges do not change: the pattern is
/// analysed once, then refilled and refactorised each iteration.
struct Solver {
    /// Unknowns: 3 per node but the first.
    dim: usize,
    triplets: Vec<Triplet<usize, usize, f64>>,
    /// Position of each diagonal entry in `triplets` (for the damping).
    diagonal: Vec<f64>,
    b: Vec<f64>,
    symbolic: Option<SymbolicLlt<usize>>,
}

impl Solver {
    fn new(g: &PoseGraph, n: usize) -> Result<Solver, GraphError> {
        for ed in &g.edges {
            if ed.from >= n || ed.to >= n {
                return Err(GraphError::BadEdge {
                    from: ed.from,
                    to: ed.to,
                    nodes: n,
                });
            }
        }
        let dim = 3 * (n - 1);
        Ok(Solver {
            dim,
            triplets: Vec::with_capacity(g.edges.len() * 36 + dim),
            diagonal: vec![0.0; dim],
            b: vec![0.0; dim],
            symbolic: None,
        })
    }

    /// Fills the lower triangle of `H` (and `b`) at the graph's estimate.
    fn assemble(&mut self, g: &PoseGraph, weights: &[f64]) {
        self.triplets.clear();
        self.b.fill(0.0);
        self.diagonal.fill(0.0);
        for (ed, &w) in g.edges.iter().zip(weights) {
            let (e, a, bj) = linearise(&g.poses[ed.from], &g.poses[ed.to], &ed.measurement);
            let om = ed.information * w;
            // Node 0 is fixed: its block is dropped.
            let blocks = [(ed.from, a), (ed.to, bj)];
            for &(i, ji) in &blocks {
                let Some(bi) = i.checked_sub(1) else { continue };
                let g_i = ji.transpose() * om * e;
                for r in 0..3 {
                    self.b[3 * bi + r] += g_i[r];
                }
                for &(j, jj) in &blocks {
                    let Some(bj) = j.checked_sub(1) else { continue };
                    if bj > bi {
                        continue;
                    }
                    let h = ji.transpose() * om * jj;
                    for r in 0..3 {
                        for c in 0..3 {
                            let (row, col) = (3 * bi + r, 3 * bj + c);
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

    /// Solves `(H + λ·diag(H)) Δ = −b`.
    fn solve(&mut self, lambda: f64) -> Result<Vec<f64>, GraphError> {
        let base = self.triplets.len();
        for (k, &d) in self.diagonal.iter().enumerate() {
            // Damping plus a tiny floor keeps gauge-free but weakly constrained
            // directions solvable.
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
        let llt = Llt::try_new_with_symbolic(symbolic, h.as_ref(), Side::Lower)
            .map_err(|_| GraphError::Singular)?;
        let mut rhs = faer::Mat::<f64>::from_fn(self.dim, 1, |i, _| -self.b[i]);
        use faer::linalg::solvers::SolveCore;
        llt.solve_in_place_with_conj(faer::Conj::No, rhs.as_mut());
        let out: Vec<f64> = (0..self.dim).map(|i| rhs[(i, 0)]).collect();
        if out.iter().any(|v| !v.is_finite()) {
            return Err(GraphError::Singular);
        }
        Ok(out)
    }
}
