//! Options of [`crate::GraphSlam`] (SPEC §5): keyframe spacing, the edges' covariance
//! floors, loop-closure search and verification, and the solver.
use crate::options::{OptionsError, at_least, non_negative, positive, unit};
use crate::{CorrelativeOptions, GraphOptions, MapperOptions};

/// How loop closures are searched for and verified.
///
/// ```
/// let o = glm_slam::LoopOptions::default();
/// assert!(o.enabled && o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopOptions {
    /// Search for loops at all (false: the registration chain only). Default true.
    pub enabled: bool,
    /// Path travelled between two keyframes before they may close a loop (metres):
    /// nearer ones are already tied by the chain. Default 6 m.
    pub min_separation: f64,
    /// Keyframes whose position may be within this distance of the current one
    /// are candidates (metres): the distance between the estimates, shortened by
    /// it, must pass [`LoopOptions::candidate_gate`] against the relative pose's
    /// covariance. Default 2 m.
    pub search_radius: f64,
    /// χ² (2 degrees of freedom) of that shortened distance against the relative
    /// translation's covariance along the graph's least uncertain path (the chain
    /// and the accepted loops). Default 9.21 (99 %).
    pub candidate_gate: f64,
    /// The verifying search's translation window covers 3σ of the relative pose,
    /// at least the correlative options' window and at most this (metres); keyframes
    /// farther than that in 3σ are not candidates. Default 16 m (after a failed
    /// chain step the relative pose's 3σ exceeds 8 m on intel).
    pub max_window: f64,
    /// Candidates below this place-signature similarity ([`crate::PlaceSignature`])
    /// are skipped. Default 0.5.
    pub min_signature: f64,
    /// A keyframe with no loop among those candidates tries the earlier keyframe
    /// whose place signature is the most similar, if at least this, wherever it
    /// is, by a search over every heading; above 1 disables it. Default 1.01
    /// (off: at 0.85 it found no loop on aces or csail, whose chains drift beyond
    /// the windows, and cost intel's ATE 0.34 → 0.39 m).
    pub place_signature: f64,
    /// Candidates verified per keyframe at most (the most similar places first,
    /// at least 2 m of path apart). Default 2.
    pub max_candidates: usize,
    /// A loop is accepted only if the share of each scan's points within 5 cm of
    /// the other's, at the refined pose, is at least this. Default 0.6.
    pub min_fitness: f64,
    /// A refinement of the current estimate (no search) is accepted when both
    /// fitness shares reach this (and it is consistent and not degenerate); else
    /// the correlative search decides. Default 0.8.
    pub accept_fitness: f64,
    /// The correlative search and its refinement must agree within this (metres;
    /// rotation counted as its arc at 1 m). Default 0.15.
    pub max_disagreement: f64,
    /// The loop's correction of the current estimate, as a χ² against the relative
    /// pose's covariance (least uncertain path) plus the loop's, must be below
    /// this. Default 100: the edges' covariances are overconfident (at 25, intel's
    /// ATE is 0.34 m instead of 0.27; freiburg-079 0.246 m either way).
    pub gate: f64,
    /// Optimise the graph after a loop is found, at most once every this many
    /// keyframes (and always at the end). Default 10.
    pub optimise_every: usize,
    /// … but at once when a loop corrects the estimate by more than this (metres):
    /// later candidates then start from the corrected poses. Default 0.3 m.
    pub optimise_correction: f64,
    /// A loop is refused when an accepted loop between nodes within this many of
    /// both its ends gives another relative pose ([`LoopOptions::pair_tolerance`]);
    /// 0 disables. Default 5.
    pub pair_window: usize,
    /// Tolerance of that check: metres (rotation as its arc at 1 m) between the two
    /// loops' `j_from_k`, growing by a quarter per node of chain between them.
    /// Default 0.3.
    pub pair_tolerance: f64,
    /// A loop correcting the estimate by more than this (metres, rotation as its arc
    /// at 1 m) is held until a loop between nodes near both its ends agrees
    /// ([`LoopOptions::pair_window`]); then both enter. Default 1.
    pub confirm_correction: f64,
    /// Fitness (both ways) a neighbouring pair needs to confirm such a loop: the
    /// two keyframes are farther apart than the loop's own. Default 0.4.
    pub confirm_fitness: f64,
    /// A keyframe at most this many after a chain step was rejected (the sequential
    /// edge is only the prior) is verified like a loop against the nodes before the
    /// gap, until one bridges it; 0 disables. Default 5.
    pub bridge_keyframes: usize,
    /// Nodes before the gap tried as references of a bridge (nearest first).
    /// Default 2.
    pub bridge_references: usize,
    /// A candidate that fails against the earlier keyframe alone is verified again
    /// against a submap of the keyframes within this much path of it (metres, both
    /// ways, placed by the graph): a corridor driven the other way round shares
    /// only its side walls with one scan of a 180° laser, but most of what it sees
    /// with the scans that looked that way. 0 disables. Default 4 m.
    pub submap_path: f64,
    /// Against the submap, the share of the current keyframe's points within 5 cm
    /// of it must reach this (the submap's own share is not asked: it sees more).
    /// Default 0.8.
    pub submap_fitness: f64,
    /// … only when the estimate turns the current keyframe by at least this from
    /// the earlier one (radians): a revisit the same way round shares enough with
    /// one scan. Default 90°.
    pub submap_min_turn: f64,
    /// … and at most this share of the submap's points in the current scan's view
    /// may lie where one of its beams passes more than 0.3 m beyond them (free
    /// space where the submap has a wall). Default 0.05.
    pub submap_see_through: f64,
    /// … and it may correct the estimate by at most this (metres, rotation as its
    /// arc at 1 m; else refused, not held for confirmation): a corridor aliases along
    /// itself over a submap's length (aces: 7 m at fitness 0.86, and the next
    /// keyframe by the same shift). Default 1.
    pub submap_max_correction: f64,
    /// The verifying correlative search; its window is centred on the estimate.
    /// Default: ±2 m, ±45°.
    pub correlative: CorrelativeOptions,
}

impl Default for LoopOptions {
    fn default() -> Self {
        LoopOptions {
            enabled: true,
            min_separation: 6.0,
            search_radius: 2.0,
            candidate_gate: 9.21,
            max_window: 16.0,
            min_signature: 0.5,
            place_signature: 1.01,
            max_candidates: 2,
            min_fitness: 0.6,
            accept_fitness: 0.8,
            max_disagreement: 0.15,
            gate: 100.0,
            optimise_every: 10,
            optimise_correction: 0.3,
            pair_window: 5,
            pair_tolerance: 0.3,
            confirm_correction: 1.0,
            confirm_fitness: 0.4,
            bridge_keyframes: 5,
            bridge_references: 2,
            submap_path: 4.0,
            submap_fitness: 0.8,
            submap_min_turn: 90f64.to_radians(),
            submap_see_through: 0.05,
            submap_max_correction: 1.0,
            correlative: CorrelativeOptions {
                window_translation: 2.0,
                window_rotation: 45f64.to_radians(),
                ..CorrelativeOptions::default()
            },
        }
    }
}

impl LoopOptions {
    /// Checks every field: distances and the gates positive (`min_separation`,
    /// `optimise_correction` and `confirm_correction` non-negative), `max_window` at
    /// least the correlative window, fractions in [0, 1],
    /// at least one candidate and one keyframe between optimisations, and the
    /// correlative options.
    ///
    /// ```
    /// let o = glm_slam::LoopOptions { min_fitness: 1.5, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "min_fitness");
    /// let o = glm_slam::LoopOptions { pair_tolerance: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "pair_tolerance");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        non_negative("min_separation", self.min_separation)?;
        positive("search_radius", self.search_radius)?;
        positive("candidate_gate", self.candidate_gate)?;
        positive("max_window", self.max_window)?;
        if self.max_window < self.correlative.window_translation {
            return Err(OptionsError::new(
                "max_window",
                "must be at least correlative.window_translation",
            ));
        }
        unit("min_signature", self.min_signature)?;
        non_negative("place_signature", self.place_signature)?;
        at_least("max_candidates", self.max_candidates, 1)?;
        unit("min_fitness", self.min_fitness)?;
        non_negative("accept_fitness", self.accept_fitness)?;
        positive("max_disagreement", self.max_disagreement)?;
        positive("gate", self.gate)?;
        at_least("optimise_every", self.optimise_every, 1)?;
        non_negative("optimise_correction", self.optimise_correction)?;
        positive("pair_tolerance", self.pair_tolerance)?;
        non_negative("confirm_correction", self.confirm_correction)?;
        unit("confirm_fitness", self.confirm_fitness)?;
        non_negative("submap_path", self.submap_path)?;
        unit("submap_fitness", self.submap_fitness)?;
        non_negative("submap_min_turn", self.submap_min_turn)?;
        unit("submap_see_through", self.submap_see_through)?;
        non_negative("submap_max_correction", self.submap_max_correction)?;
        self.correlative
            .validate()
            .map_err(|e| e.within("correlative"))
    }
}

/// Dense constraints of [`crate::GraphSlam::finish`]: once the loops have made the
/// graph consistent, every keyframe is aligned by the mapper's matcher with earlier
/// keyframes near it at the optimised poses (not only the few loop candidates), and
/// the graph is optimised again with those edges (robust, like the loops).
///
/// ```
/// let o = glm_slam::DenseOptions::default();
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseOptions {
    /// Rounds of alignment and optimisation (0: none). Default 3.
    pub passes: usize,
    /// Earlier keyframes within this distance of the keyframe at the optimised
    /// poses are aligned with it (metres). Default 3 m.
    pub radius: f64,
    /// … and turned at most this much from it (radians). Default 60°.
    pub max_rotation: f64,
    /// Pairs fewer nodes apart than this are skipped (1: every pair but the
    /// sequential edges). Default 2.
    pub min_nodes: usize,
    /// Earlier keyframes aligned per keyframe at most: the nearest first, each at
    /// least [`DenseOptions::spread`] nodes from those already taken. Default 8.
    pub per_keyframe: usize,
    /// Nodes between two earlier keyframes taken for one keyframe. Default 3.
    pub spread: usize,
    /// Both fitness shares must reach this. Default 0.6 (at 0.7 intel keeps
    /// 133 of its 442 pairs and its ATE 0.188 m instead of 0.142; sparse 1°
    /// scans rarely reach 0.8 even when aligned).
    pub min_fitness: f64,
    /// The alignment may correct the optimised relative pose by at most this
    /// (metres, rotation as its arc at 1 m). Default 0.6 (at 0.3 or 0.45 intel's
    /// ATE is 0.26 m: the corrections the stretch after a failed step needs are
    /// refused and the small ones hold it where it is).
    pub max_correction: f64,
}

impl Default for DenseOptions {
    fn default() -> Self {
        DenseOptions {
            passes: 3,
            radius: 3.0,
            max_rotation: 60f64.to_radians(),
            min_nodes: 2,
            per_keyframe: 8,
            spread: 3,
            min_fitness: 0.6,
            max_correction: 0.6,
        }
    }
}

impl DenseOptions {
    /// Checks every field: distances and the rotation positive, at least one node
    /// apart and one keyframe per keyframe, the fitness in [0, 1].
    ///
    /// ```
    /// let o = glm_slam::DenseOptions { radius: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "radius");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        positive("radius", self.radius)?;
        positive("max_rotation", self.max_rotation)?;
        at_least("min_nodes", self.min_nodes, 1)?;
        at_least("per_keyframe", self.per_keyframe, 1)?;
        unit("min_fitness", self.min_fitness)?;
        positive("max_correction", self.max_correction)
    }
}

/// Options of [`crate::GraphSlam`].
///
/// ```
/// let o = glm_slam::SlamOptions::default();
/// assert_eq!(o.keyframe_translation, 0.3);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlamOptions {
    /// The registration chain (its own maps are not built; no local submap: with the
    /// Mapper's 3-scan submap the ATE after loops rose on the pose graph's tuning logs,
    /// intel 0.222 → 0.250 m and freiburg-079 0.226 → 0.230 m).
    pub mapper: MapperOptions,
    /// A scan becomes a keyframe (a node of the graph) once it is this far from the
    /// last keyframe (metres); 0 makes every scan one. Default 0.3 m.
    pub keyframe_translation: f64,
    /// … or turned this much from it (radians). Default 10°.
    pub keyframe_rotation: f64,
    /// Standard deviation added in quadrature to the matcher's translation σ of
    /// every measured edge (metres): the matcher's `σ̂² H⁻¹` ignores systematic
    /// errors (association, the reference scan's own noise). Default 0.02 m.
    pub sigma_translation_floor: f64,
    /// The same for rotation (radians). Default 0.3°.
    pub sigma_rotation_floor: f64,
    /// σ of translation of a chain step whose alignment was rejected (the prior
    /// was used; metres). Default 0.5 m.
    pub sigma_translation_failed: f64,
    /// σ of rotation of such a step (radians). Default 10° (below those steps' RMS
    /// errors in the CARMEN logs without odometry, 13–46°, but larger values let
    /// the failed steps absorb the loops' corrections: intel's ATE 0.34 → 0.65 m
    /// at 20° or 30°).
    pub sigma_rotation_failed: f64,
    /// σ of translation added along the unconstrained direction of a degenerate
    /// step (metres): the matcher's covariance is small there, but the translation
    /// along it is the prior's (a corridor). Default 0.5 m.
    pub sigma_weak_direction: f64,
    /// σ of translation added to a step per unit of missing fitness (metres): a
    /// step with fitness `f` ([`crate::MapperStep::fitness`]) gets
    /// `(1 − f) · sigma_translation_unfit` more, so that a step half of whose
    /// points miss the reference yields to the loops. Default 0.5 m.
    pub sigma_translation_unfit: f64,
    /// The same for rotation (radians). Default 5°.
    pub sigma_rotation_unfit: f64,
    /// Loop closure.
    pub loops: LoopOptions,
    /// Dense constraints between nearby keyframes once the loops are closed.
    pub dense: DenseOptions,
    /// The solver.
    pub graph: GraphOptions,
}

impl Default for SlamOptions {
    fn default() -> Self {
        SlamOptions {
            mapper: {
                let mut m = MapperOptions {
                    build_maps: false,
                    ..MapperOptions::default()
                };
                m.hypotheses.submap.scans = 1;
                m
            },
            keyframe_translation: 0.3,
            keyframe_rotation: 10f64.to_radians(),
            sigma_translation_floor: 0.02,
            sigma_rotation_floor: 0.3f64.to_radians(),
            sigma_translation_failed: 0.5,
            sigma_rotation_failed: 10f64.to_radians(),
            sigma_weak_direction: 0.5,
            sigma_translation_unfit: 0.5,
            sigma_rotation_unfit: 5f64.to_radians(),
            loops: LoopOptions::default(),
            dense: DenseOptions::default(),
            graph: GraphOptions::default(),
        }
    }
}

impl SlamOptions {
    /// Checks every field: keyframe spacing non-negative, σ's positive (the widening
    /// σ's non-negative), and the
    /// mapper, loop and graph options.
    ///
    /// ```
    /// let o = glm_slam::SlamOptions { sigma_translation_floor: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "sigma_translation_floor");
    /// let o = glm_slam::SlamOptions { sigma_weak_direction: -1.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "sigma_weak_direction");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        self.mapper.validate().map_err(|e| e.within("mapper"))?;
        non_negative("keyframe_translation", self.keyframe_translation)?;
        non_negative("keyframe_rotation", self.keyframe_rotation)?;
        positive("sigma_translation_floor", self.sigma_translation_floor)?;
        positive("sigma_rotation_floor", self.sigma_rotation_floor)?;
        positive("sigma_translation_failed", self.sigma_translation_failed)?;
        positive("sigma_rotation_failed", self.sigma_rotation_failed)?;
        non_negative("sigma_weak_direction", self.sigma_weak_direction)?;
        non_negative("sigma_translation_unfit", self.sigma_translation_unfit)?;
        non_negative("sigma_rotation_unfit", self.sigma_rotation_unfit)?;
        self.loops.validate().map_err(|e| e.within("loops"))?;
        self.dense.validate().map_err(|e| e.within("dense"))?;
        self.graph.validate().map_err(|e| e.within("graph"))
    }
}
