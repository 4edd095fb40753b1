//! Pose-graph SLAM over keyframes (SPEC §5; thesis §6.2's future work): the
//! [`Mapper`]'s registration chain gives the sequential edges (each with the
//! matcher's covariance, floored); every keyframe looks for loop closures among
//! earlier keyframes near its estimate whose place signature is similar, verifies
//! each by a correlative search refined by the mapper's matcher, and adds the
//! accepted ones as robust loop edges; the graph is optimised when loops arrive and
//! at the end.
use crate::graph::{EdgeKind, GraphError, PoseGraph};
use crate::options::OptionsError;
use crate::place::PlaceSignature;
use crate::{Keyframe, Mapper, MapperStep, ScanMatcher, SlamOptions};
use glm_extract::{LineMap, Scan};
use glm_fit::Pose2;
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;
use std::time::Instant;

mod dense;
mod loop_submap;
mod loops;

/// Why a loop-closure candidate was not accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoopRejection {
    /// The correlative search found no pose, or the refinement failed.
    NoMatch,
    /// The correlative pose and its refinement disagree.
    Unstable,
    /// Too few points of either scan fit the other at the refined pose.
    Unfit,
    /// The refined alignment is degenerate (a corridor).
    Degenerate,
    /// The correction is implausible given the chain's uncertainty, or the loop
    /// contradicts an accepted neighbouring one.
    Inconsistent,
    /// The loop corrects the estimate by much and no neighbouring loop agrees
    /// (yet: it is held, and enters when one does).
    Unconfirmed,
}

/// A verified loop-closure candidate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopAttempt {
    /// The earlier keyframe (node index).
    pub reference: usize,
    /// The current keyframe (node index).
    pub current: usize,
    /// Place-signature similarity of the two.
    pub signature: f64,
    /// The verified `reference_from_current`, or why it was refused.
    pub outcome: Result<Pose2, LoopRejection>,
    /// The smaller of the two fitness shares (0 when not computed).
    pub fitness: f64,
}

/// What [`GraphSlam::add`] did with one scan.
#[derive(Debug, Clone)]
pub struct SlamStep {
    /// The registration chain's step.
    pub chain: MapperStep,
    /// The node index, when the scan became a keyframe.
    pub keyframe: Option<usize>,
    /// Loop-closure candidates verified for it.
    pub loops: Vec<LoopAttempt>,
    /// Whether the graph was optimised after it.
    pub optimised: bool,
}

/// A node of the graph with what loop closure and the maps need.
struct Node {
    scan_index: usize,
    keyframe: Arc<Keyframe>,
    signature: PlaceSignature,
    /// Path length from the first scan (metres, along the chain).
    path: f64,
}

/// Counts of a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GraphSlamSummary {
    /// Scans added.
    pub scans: usize,
    /// Keyframes (graph nodes).
    pub keyframes: usize,
    /// Loop candidates verified.
    pub loops_tried: usize,
    /// Loops accepted into the graph.
    pub loops_accepted: usize,
    /// Loops refused by verification.
    pub loops_rejected: usize,
    /// Accepted loops the robust kernel switched off (final weight below 0.5).
    pub loops_down_weighted: usize,
    /// Optimisations run.
    pub optimisations: usize,
    /// Wall time of loop search and verification, seconds.
    pub loop_seconds: f64,
    /// Wall time of the optimisations, seconds.
    pub optimise_seconds: f64,
    /// Bridges of failed chain steps verified ([`crate::LoopOptions::bridge_keyframes`];
    /// counted among the loops too).
    pub bridges_tried: usize,
    /// Of which accepted.
    pub bridges_accepted: usize,
    /// Dense constraints added by [`GraphSlam::finish`] ([`crate::DenseOptions`]).
    pub dense_accepted: usize,
}

/// Pose-graph SLAM: the registration chain, loop closure and a sparse optimiser.
///
/// ```
/// use glm_extract::{LineMap, Scan};
/// use glm_fit::Point2;
/// use glm_slam::{GraphSlam, SlamOptions, matcher};
/// let pts: Vec<Point2> = (0..50).map(|i| Point2::new(2.0, -1.0 + 0.04 * i as f64))
///     .chain((0..50).map(|i| Point2::new(2.0 - 0.04 * i as f64, 1.0))).collect();
/// let scan = Scan::from_points(&pts).unwrap();
/// let mut lines = LineMap::new();
/// lines.push_fitted(&scan, 0..50, 0.01).unwrap();
/// lines.push_fitted(&scan, 50..100, 0.01).unwrap();
/// let mut slam = GraphSlam::new(matcher("glm").unwrap(), SlamOptions::default()).unwrap();
/// slam.add(&scan, &lines, None);
/// slam.add(&scan, &lines, None);
/// slam.finish().unwrap();
/// assert_eq!(slam.trajectory().len(), 2);
/// assert_eq!(slam.summary().keyframes, 1);
/// ```
pub struct GraphSlam {
    mapper: Mapper,
    options: SlamOptions,
    searches: loops::Searches,
    graph: PoseGraph,
    nodes: Vec<Node>,
    /// For every node, its edges: the other node and the covariance of
    /// `this_from_other`'s coordinates.
    links: Vec<Vec<(usize, Matrix3<f64>)>>,
    /// For every scan: its node and `node_from_scan`.
    scans: Vec<(usize, Pose2)>,
    /// Keyframe scans and their line maps (for the maps), by node.
    kept: Vec<(Scan, LineMap)>,
    since: Pose2,
    since_covariance: Matrix3<f64>,
    path: f64,
    pending: bool,
    /// A loop corrected the estimate by much: optimise now.
    urgent: bool,
    /// The loops accepted: `(j, k, j_from_k)`.
    accepted_loops: Vec<(usize, usize, Pose2)>,
    /// Verified loops waiting for a neighbouring one to agree: `(j, k, j_from_k, Σ)`.
    held: Vec<(usize, usize, Pose2, Matrix3<f64>)>,
    /// A rejected chain step since the last keyframe.
    failed_since: bool,
    /// The last node whose sequential edge holds a rejected step, until bridged.
    gap: Option<usize>,
    last_optimised: usize,
    summary: GraphSlamSummary,
}

/// Covariance of `a · b` from those of `a` and `b` (first order).
pub(crate) fn compose_covariance(
    a: &Pose2,
    b: &Pose2,
    ca: &Matrix3<f64>,
    cb: &Matrix3<f64>,
) -> Matrix3<f64> {
    let (s, c) = a.theta().sin_cos();
    let ja = Matrix3::new(
        1.0,
        0.0,
        -s * b.x() - c * b.y(),
        0.0,
        1.0,
        c * b.x() - s * b.y(),
        0.0,
        0.0,
        1.0,
    );
    let jb = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    ja * ca * ja.transpose() + jb * cb * jb.transpose()
}

/// The covariance of a measurement `z`'s coordinates expressed as that of the graph
/// edge's error (translation in `z`'s own frame): `diag(R_zᵀ, 1) Σ diag(R_z, 1)`.
fn edge_frame(cov: &Matrix3<f64>, z: &Pose2) -> Matrix3<f64> {
    let (s, c) = z.theta().sin_cos();
    let r = Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
    r * cov * r.transpose()
}

/// `Σ⁻¹`, or `None` when singular or not finite.
fn information(cov: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let inv = cov.try_inverse()?;
    let inv = (inv + inv.transpose()) * 0.5;
    inv.iter().all(|v| v.is_finite()).then_some(inv)
}

impl GraphSlam {
    /// Pose-graph SLAM registering with `matcher`, after [`SlamOptions::validate`].
    pub fn new(
        matcher: Box<dyn ScanMatcher>,
        options: SlamOptions,
    ) -> Result<GraphSlam, OptionsError> {
        options.validate()?;
        Ok(GraphSlam {
            mapper: Mapper::new(matcher, options.mapper)?,
            searches: loops::Searches::new(&options.loops),
            options,
            graph: PoseGraph::new(),
            nodes: Vec::new(),
            links: Vec::new(),
            scans: Vec::new(),
            kept: Vec::new(),
            since: Pose2::identity(),
            since_covariance: Matrix3::zeros(),
            path: 0.0,
            pending: false,
            urgent: false,
            accepted_loops: Vec::new(),
            held: Vec::new(),
            failed_since: false,
            gap: None,
            last_optimised: 0,
            summary: GraphSlamSummary::default(),
        })
    }

    /// The covariance of a chain step: the matcher's with the floors, widened by the
    /// missing fitness and along a degenerate step's weak direction; or the failed
    /// step's.
    fn step_covariance(&self, step: &MapperStep) -> Matrix3<f64> {
        let o = &self.options;
        let failed = Matrix3::from_diagonal(&Vector3::new(
            o.sigma_translation_failed.powi(2),
            o.sigma_translation_failed.powi(2),
            o.sigma_rotation_failed.powi(2),
        ));
        match &step.alignment {
            Some(Ok(a)) if step.accepted && a.covariance.iter().all(|v| v.is_finite()) => {
                let c = self.floored(&a.covariance);
                // Bounded by the failed step's (the unconstrained direction of a
                // degenerate alignment came from the prior).
                let mut c = if c[(0, 0)] + c[(1, 1)] > failed[(0, 0)] + failed[(1, 1)]
                    || c[(2, 2)] > failed[(2, 2)]
                {
                    failed
                } else {
                    c
                };
                // `σ̂² H⁻¹` measures the noise at the chosen minimum, not the chance
                // that it is the wrong one: points off the reference's surface are.
                let miss = (1.0 - step.fitness).clamp(0.0, 1.0);
                let (st, sr) = (
                    miss * o.sigma_translation_unfit,
                    miss * o.sigma_rotation_unfit,
                );
                c += Matrix3::from_diagonal(&Vector3::new(st * st, st * st, sr * sr));
                if let Some(u) = step.weak_direction {
                    let w = o.sigma_weak_direction.powi(2);
                    c[(0, 0)] += w * u.x * u.x;
                    c[(0, 1)] += w * u.x * u.y;
                    c[(1, 0)] += w * u.x * u.y;
                    c[(1, 1)] += w * u.y * u.y;
                }
                c
            }
            _ => failed,
        }
    }

    /// Registers the next scan (with its line map and, when the log has it, its
    /// odometry pose); a keyframe looks for loop closures.
    pub fn add(&mut self, scan: &Scan, lines: &LineMap, odometry: Option<Pose2>) -> SlamStep {
        let chain = self.mapper.add(scan, lines, odometry);
        self.summary.scans += 1;
        let mut out = SlamStep {
            chain,
            keyframe: None,
            loops: Vec::new(),
            optimised: false,
        };
        let index = out.chain.index;
        let traj = self.mapper.trajectory();
        if index == 0 {
            self.new_node(index, scan, lines, Pose2::identity(), Matrix3::zeros());
            out.keyframe = Some(0);
            return out;
        }
        let motion = traj[index - 1].inverse() * traj[index];
        let cov = self.step_covariance(&out.chain);
        self.failed_since |= !out.chain.accepted;
        self.since_covariance =
            compose_covariance(&self.since, &motion, &self.since_covariance, &cov);
        self.since = self.since * motion;
        self.path += motion.x().hypot(motion.y());
        let o = &self.options;
        let is_keyframe = self.since.x().hypot(self.since.y()) >= o.keyframe_translation
            || glm_fit::wrap_angle(self.since.theta()).abs() >= o.keyframe_rotation;
        let last = self.nodes.len() - 1;
        if !is_keyframe {
            self.scans.push((last, self.since));
            return out;
        }
        let (m, c) = (self.since, self.since_covariance);
        let k = self.new_node(index, scan, lines, m, c);
        out.keyframe = Some(k);
        if self.options.loops.enabled {
            let t0 = Instant::now();
            out.loops = self.bridge(k);
            if self.urgent {
                out.optimised = self.optimise().is_ok();
            }
            out.loops.extend(self.close_loops(k));
            self.summary.loop_seconds += t0.elapsed().as_secs_f64();
            if self.pending
                && (self.urgent || k >= self.last_optimised + self.options.loops.optimise_every)
            {
                out.optimised = self.optimise().is_ok();
            }
        }
        out
    }

    fn new_node(
        &mut self,
        index: usize,
        scan: &Scan,
        lines: &LineMap,
        previous_from_this: Pose2,
        covariance: Matrix3<f64>,
    ) -> usize {
        let keyframe = self.mapper.last_keyframe().unwrap_or_else(|| {
            Arc::new(Keyframe::build(scan, lines, &self.options.mapper.keyframe))
        });
        let signature = PlaceSignature::of(keyframe.segments());
        self.links.push(Vec::new());
        let k = match self.nodes.len() {
            0 => self.graph.add_node(Pose2::identity()),
            n => {
                let world = self.graph.pose(n - 1) * previous_from_this;
                let k = self.graph.add_node(world);
                let info = information(&edge_frame(&covariance, &previous_from_this))
                    .unwrap_or_else(|| Matrix3::identity() * 1e-6);
                // Indices are valid and the values finite by construction.
                let _ =
                    self.graph
                        .add_edge(n - 1, k, previous_from_this, info, EdgeKind::Sequential);
                self.link(n - 1, k, previous_from_this, covariance);
                k
            }
        };
        if std::mem::take(&mut self.failed_since) {
            self.gap = Some(k);
        }
        self.nodes.push(Node {
            scan_index: index,
            keyframe,
            signature,
            path: self.path,
        });
        self.kept.push((scan.clone(), lines.clone()));
        self.scans.push((k, Pose2::identity()));
        self.since = Pose2::identity();
        self.since_covariance = Matrix3::zeros();
        self.summary.keyframes = self.nodes.len();
        k
    }

    /// A matcher's covariance with the floors added.
    fn floored(&self, cov: &Matrix3<f64>) -> Matrix3<f64> {
        let o = &self.options;
        let floor = Matrix3::from_diagonal(&Vector3::new(
            o.sigma_translation_floor.powi(2),
            o.sigma_translation_floor.powi(2),
            o.sigma_rotation_floor.powi(2),
        ));
        if cov.iter().all(|v| v.is_finite()) {
            (cov + cov.transpose()) * 0.5 + floor
        } else {
            floor
        }
    }

    /// Adds a loop edge from another source (a place recognised by other means):
    /// `reference_from_current` between nodes `reference` and `current` with its
    /// covariance; it goes through the robust kernel like the verified loops and is
    /// used at the next optimisation.
    pub fn add_loop(
        &mut self,
        reference: usize,
        current: usize,
        reference_from_current: Pose2,
        covariance: Matrix3<f64>,
    ) -> Result<usize, GraphError> {
        let info = information(&edge_frame(&covariance, &reference_from_current))
            .ok_or(GraphError::Invalid { what: "covariance" })?;
        let k = self.graph.add_edge(
            reference,
            current,
            reference_from_current,
            info,
            EdgeKind::Loop,
        )?;
        self.link(reference, current, reference_from_current, covariance);
        self.pending = true;
        Ok(k)
    }

    /// Optimises the graph now.
    pub fn optimise(&mut self) -> Result<(), GraphError> {
        let t0 = Instant::now();
        let r = self.graph.optimise(&self.options.graph);
        self.summary.optimise_seconds += t0.elapsed().as_secs_f64();
        self.summary.optimisations += 1;
        self.pending = false;
        self.urgent = false;
        self.last_optimised = self.nodes.len().saturating_sub(1);
        self.summary.loops_down_weighted = self
            .graph
            .edges()
            .iter()
            .filter(|e| e.kind == EdgeKind::Loop && e.weight < 0.5)
            .count();
        r.map(|_| ())
    }

    /// Ends the run: optimises when loops arrived since the last optimisation,
    /// then adds the dense constraints ([`crate::DenseOptions`]) and optimises with
    /// them, round by round (only when loops were closed: a chain alone gives no
    /// consistent poses to start from).
    pub fn finish(&mut self) -> Result<(), GraphError> {
        if self.pending {
            self.optimise()?;
        }
        if !self.options.loops.enabled || self.summary.loops_accepted == 0 {
            return Ok(());
        }
        for _ in 0..self.options.dense.passes {
            let t0 = Instant::now();
            let added = self.densify();
            self.summary.loop_seconds += t0.elapsed().as_secs_f64();
            self.summary.dense_accepted += added;
            if added == 0 {
                break;
            }
            self.optimise()?;
        }
        Ok(())
    }

    /// The estimated `world_from_scan` of every scan added (the graph's keyframe
    /// poses, other scans rigidly attached to their keyframe).
    pub fn trajectory(&self) -> Vec<Pose2> {
        self.trajectory_on(self.graph.poses())
    }

    /// The `world_from_scan` of every scan added, its keyframe placed at
    /// `world_from_keyframe[node]` (e.g. [`crate::refine_with_lines`]'s poses).
    /// A slice shorter than the graph leaves the missing keyframes' scans at their
    /// graph poses.
    pub fn trajectory_on(&self, world_from_keyframe: &[Pose2]) -> Vec<Pose2> {
        self.scans
            .iter()
            .map(|(n, rel)| {
                world_from_keyframe
                    .get(*n)
                    .copied()
                    .unwrap_or(self.graph.pose(*n))
                    * *rel
            })
            .collect()
    }

    /// The registration chain's own trajectory (no loop closure).
    pub fn chain_trajectory(&self) -> &[Pose2] {
        self.mapper.trajectory()
    }

    /// The pose graph.
    pub fn graph(&self) -> &PoseGraph {
        &self.graph
    }

    /// Each keyframe's scan index, `world_from_scan`, scan and line map.
    pub fn keyframes(&self) -> impl Iterator<Item = (usize, Pose2, &Scan, &LineMap)> {
        self.nodes
            .iter()
            .zip(&self.kept)
            .enumerate()
            .map(|(k, (n, (s, l)))| (n.scan_index, self.graph.pose(k), s, l))
    }

    /// Counts and times of the run so far.
    pub fn summary(&self) -> GraphSlamSummary {
        self.summary
    }

    /// Chain steps whose alignment failed.
    pub fn failures(&self) -> usize {
        self.mapper.failures()
    }

    /// The matcher's name.
    pub fn matcher_name(&self) -> &str {
        self.mapper.matcher_name()
    }
}
