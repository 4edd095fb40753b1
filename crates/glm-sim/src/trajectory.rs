//! Trajectories: an action macro or a path of waypoints (SPEC §3, thesis app. C.3.2).
//!
//! File shapes (metres, radians):
//! - path: `{"start": {"x", "y", "theta"}, "path": {"waypoints": [[x, y], …], "step": f}}`
//!   — for each waypoint the robot turns toward it (one turn), then advances in
//!   `ceil(L/step)` equal steps (L the distance to the waypoint) and fires the laser
//!   after every step. A waypoint equal to the current position is skipped.
//! - macro: `{"start": …, "macro": {"step": f, "turn": f, "actions": ["forward",
//!   "backward", "fire", "turn_cw", "turn_ccw", …]}}` — each action moves by `step`,
//!   turns by `turn` (clockwise = negative angle) or fires.
//!
//! Both accept an optional `"odometry": {"sigma_d": f, "sigma_theta": f}`
//! ([`OdometryNoise`], defaults from [`OdometryNoise::default`]).
use crate::{OdometryNoise, TrajectoryError};
use glm_fit::{Point2, Pose2};
use serde::{Deserialize, Serialize};

/// One action of a macro.
///
/// ```
/// let a: glm_sim::Action = serde_json::from_str("\"turn_ccw\"").unwrap();
/// assert_eq!(a, glm_sim::Action::TurnCcw);
/// assert!(serde_json::from_str::<glm_sim::Action>("\"jump\"").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Action {
    /// Advance one step.
    Forward,
    /// Move back one step.
    Backward,
    /// Fire the laser (record a scan).
    Fire,
    /// Turn clockwise by the turn step.
    TurnCw,
    /// Turn counter-clockwise by the turn step.
    TurnCcw,
}

/// What the robot does: a macro of actions or a path of waypoints.
///
/// ```
/// use glm_sim::{Action, Plan};
/// let plan = Plan::Macro { step: 0.1, turn: 0.1, actions: vec![Action::Forward, Action::Fire] };
/// assert!(matches!(plan, Plan::Macro { .. }));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// Waypoints (metres) and the maximum step length (metres).
    Path {
        /// Waypoints, world frame, metres.
        waypoints: Vec<Point2>,
        /// Maximum step length, metres (> 0).
        step: f64,
    },
    /// An action macro.
    Macro {
        /// Step length of forward/backward, metres (> 0).
        step: f64,
        /// Turn step, radians (> 0).
        turn: f64,
        /// The actions, in order.
        actions: Vec<Action>,
    },
}

/// An elementary motion command, the expansion of a [`Plan`].
///
/// ```
/// let c = glm_sim::Command::Move(0.1);
/// assert_eq!(c, glm_sim::Command::Move(0.1));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Move along the heading by this many metres (negative: backward).
    Move(f64),
    /// Turn by this many radians (counter-clockwise positive).
    Turn(f64),
    /// Fire the laser.
    Fire,
}

/// A validated trajectory: start pose, plan and odometry noise.
///
/// ```
/// let t = glm_sim::Trajectory::from_json(r#"{"start": {"x": 0, "y": 0, "theta": 0},
///     "path": {"waypoints": [[1.0, 0.0]], "step": 0.25}}"#).unwrap();
/// assert_eq!(t.scan_count(), 4);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    start: Pose2,
    plan: Plan,
    odometry: OdometryNoise,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseRecord {
    x: f64,
    y: f64,
    theta: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PathRecord {
    waypoints: Vec<[f64; 2]>,
    step: f64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MacroRecord {
    step: f64,
    turn: f64,
    actions: Vec<Action>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrajectoryFile {
    start: PoseRecord,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    path: Option<PathRecord>,
    #[serde(default, rename = "macro", skip_serializing_if = "Option::is_none")]
    macro_: Option<MacroRecord>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    odometry: Option<OdometryNoise>,
}

impl Trajectory {
    /// A trajectory, validated: finite start, waypoints and steps; `step > 0`,
    /// `turn > 0`; `σ_d, σ_θ ≥ 0`.
    ///
    /// ```
    /// use glm_fit::{Point2, Pose2};
    /// use glm_sim::{OdometryNoise, Plan, Trajectory};
    /// let plan = Plan::Path { waypoints: vec![Point2::new(1.0, 0.0)], step: 0.0 };
    /// assert!(Trajectory::new(Pose2::identity(), plan, OdometryNoise::none()).is_err());
    /// ```
    pub fn new(
        start: Pose2,
        plan: Plan,
        odometry: OdometryNoise,
    ) -> Result<Trajectory, TrajectoryError> {
        let bad = |field, reason| Err(TrajectoryError::Invalid { field, reason });
        if !start.is_finite() {
            return bad("start", "not finite");
        }
        let (Plan::Path { step, .. } | Plan::Macro { step, .. }) = &plan;
        if !(step.is_finite() && *step > 0.0) {
            return bad("step", "must be finite and > 0");
        }
        match &plan {
            Plan::Path { waypoints, .. } => {
                if waypoints
                    .iter()
                    .any(|p| !p.x.is_finite() || !p.y.is_finite())
                {
                    return bad("waypoints", "not finite");
                }
            }
            Plan::Macro { turn, .. } => {
                if !(turn.is_finite() && *turn > 0.0) {
                    return bad("turn", "must be finite and > 0");
                }
            }
        }
        odometry.validate()?;
        let t = Trajectory {
            start,
            plan,
            odometry,
        };
        // Guard against absurd expansions (e.g. a tiny step over a huge distance).
        if t.command_count() > 50_000_000 {
            return bad("step", "the path expands to more than 5e7 commands");
        }
        Ok(t)
    }

    /// Parses a trajectory file (see the module docs) and validates it. An unknown
    /// action is a [`TrajectoryError::Json`] naming it.
    pub fn from_json(text: &str) -> Result<Trajectory, TrajectoryError> {
        let f: TrajectoryFile =
            serde_json::from_str(text).map_err(|e| TrajectoryError::Json(e.to_string()))?;
        let start = Pose2::new(f.start.x, f.start.y, f.start.theta);
        let plan = match (f.path, f.macro_) {
            (Some(p), None) => Plan::Path {
                waypoints: p
                    .waypoints
                    .iter()
                    .map(|w| Point2::new(w[0], w[1]))
                    .collect(),
                step: p.step,
            },
            (None, Some(m)) => Plan::Macro {
                step: m.step,
                turn: m.turn,
                actions: m.actions,
            },
            _ => return Err(TrajectoryError::PlanChoice),
        };
        Trajectory::new(start, plan, f.odometry.unwrap_or_default())
    }

    /// The trajectory as a pretty-printed trajectory file.
    ///
    /// ```
    /// let t = glm_sim::benchmark().trajectory;
    /// assert_eq!(glm_sim::Trajectory::from_json(&t.to_json()).unwrap(), t);
    /// ```
    pub fn to_json(&self) -> String {
        let (path, macro_) = match &self.plan {
            Plan::Path { waypoints, step } => (
                Some(PathRecord {
                    waypoints: waypoints.iter().map(|p| [p.x, p.y]).collect(),
                    step: *step,
                }),
                None,
            ),
            Plan::Macro {
                step,
                turn,
                actions,
            } => (
                None,
                Some(MacroRecord {
                    step: *step,
                    turn: *turn,
                    actions: actions.clone(),
                }),
            ),
        };
        let f = TrajectoryFile {
            start: PoseRecord {
                x: self.start.x(),
                y: self.start.y(),
                theta: self.start.theta(),
            },
            path,
            macro_,
            odometry: Some(self.odometry),
        };
        let mut s = serde_json::to_string_pretty(&f).unwrap_or_default();
        s.push('\n');
        s
    }

    /// The start pose (`world_from_robot` at time 0).
    ///
    /// ```
    /// assert!(glm_sim::benchmark().trajectory.start().is_finite());
    /// ```
    pub fn start(&self) -> Pose2 {
        self.start
    }

    /// The plan.
    ///
    /// ```
    /// assert!(matches!(glm_sim::benchmark().trajectory.plan(), glm_sim::Plan::Path { .. }));
    /// ```
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The odometry noise.
    ///
    /// ```
    /// assert!(glm_sim::benchmark().trajectory.odometry().sigma_d >= 0.0);
    /// ```
    pub fn odometry(&self) -> OdometryNoise {
        self.odometry
    }

    fn command_count(&self) -> usize {
        match &self.plan {
            Plan::Macro { actions, .. } => actions.len(),
            Plan::Path { waypoints, step } => {
                let mut at = Point2::new(self.start.x(), self.start.y());
                let mut n = 0usize;
                for w in waypoints {
                    let l = (w - at).norm();
                    n = n.saturating_add(2 * path_steps(l, *step) + 1);
                    at = *w;
                }
                n
            }
        }
    }

    /// Number of scans the trajectory fires.
    ///
    /// ```
    /// assert_eq!(glm_sim::benchmark().trajectory.scan_count(), 350);
    /// ```
    pub fn scan_count(&self) -> usize {
        fire_count(&self.commands())
    }

    /// The plan expanded to elementary commands. Path turns are computed from the
    /// planned (true) positions, so the true trajectory visits every waypoint.
    ///
    /// ```
    /// use glm_sim::{Command, Trajectory};
    /// let t = Trajectory::from_json(r#"{"start": {"x": 0, "y": 0, "theta": 0},
    ///     "macro": {"step": 0.1, "turn": 0.5, "actions": ["turn_cw", "backward", "fire"]}}"#).unwrap();
    /// assert_eq!(t.commands(), vec![Command::Turn(-0.5), Command::Move(-0.1), Command::Fire]);
    /// ```
    pub fn commands(&self) -> Vec<Command> {
        let mut out = Vec::new();
        match &self.plan {
            Plan::Macro {
                step,
                turn,
                actions,
            } => {
                for a in actions {
                    out.push(match a {
                        Action::Forward => Command::Move(*step),
                        Action::Backward => Command::Move(-*step),
                        Action::Fire => Command::Fire,
                        Action::TurnCw => Command::Turn(-*turn),
                        Action::TurnCcw => Command::Turn(*turn),
                    });
                }
            }
            Plan::Path { waypoints, step } => {
                let mut at = Point2::new(self.start.x(), self.start.y());
                let mut heading = self.start.theta();
                for w in waypoints {
                    let v = w - at;
                    let l = v.norm();
                    let n = path_steps(l, *step);
                    if n == 0 {
                        continue;
                    }
                    let bearing = v.y.atan2(v.x);
                    let turn = glm_fit::wrap_angle(bearing - heading);
                    if turn != 0.0 {
                        out.push(Command::Turn(turn));
                    }
                    heading = glm_fit::wrap_angle(heading + turn);
                    let d = l / n as f64;
                    for _ in 0..n {
                        out.push(Command::Move(d));
                        out.push(Command::Fire);
                    }
                    at = *w;
                }
            }
        }
        out
    }
}

/// Number of equal steps of length ≤ `step` covering `l` (0 when `l` is 0).
/// The number of [`Command::Fire`] in `commands`: the scans they produce.
pub(crate) fn fire_count(commands: &[Command]) -> usize {
    commands
        .iter()
        .filter(|c| matches!(c, Command::Fire))
        .count()
}

fn path_steps(l: f64, step: f64) -> usize {
    if l <= 1e-12 {
        0
    } else {
        let n = (l / step - 1e-9).ceil();
        if n.is_finite() {
            n.max(1.0) as usize
        } else {
            usize::MAX / 4
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn path_turns_toward_waypoints_and_steps_evenly() {
        let t = Trajectory::from_json(
            r#"{"start": {"x": 0, "y": 0, "theta": 0},
                "path": {"waypoints": [[1.0, 0.0], [1.0, 0.0], [1.0, 0.25]], "step": 0.3}}"#,
        )
        .unwrap();
        let c = t.commands();
        // 1 m in 4 steps of 0.25 (no initial turn), the duplicate waypoint skipped,
        // then a quarter turn and one step of 0.25.
        let mut expected = vec![];
        for _ in 0..4 {
            expected.push(Command::Move(0.25));
            expected.push(Command::Fire);
        }
        expected.push(Command::Turn(FRAC_PI_2));
        expected.push(Command::Move(0.25));
        expected.push(Command::Fire);
        assert_eq!(c, expected);
        assert_eq!(t.scan_count(), 5);
    }

    #[test]
    fn invalid_trajectories() {
        let start = r#""start": {"x": 0, "y": 0, "theta": 0}"#;
        let both = format!(
            r#"{{{start}, "path": {{"waypoints": [], "step": 1}}, "macro": {{"step": 1, "turn": 1, "actions": []}}}}"#
        );
        assert_eq!(
            Trajectory::from_json(&both).unwrap_err(),
            TrajectoryError::PlanChoice
        );
        let neither = format!("{{{start}}}");
        assert_eq!(
            Trajectory::from_json(&neither).unwrap_err(),
            TrajectoryError::PlanChoice
        );
        let bad_step = format!(r#"{{{start}, "path": {{"waypoints": [[1, 1]], "step": -1}}}}"#);
        assert!(matches!(
            Trajectory::from_json(&bad_step),
            Err(TrajectoryError::Invalid { field: "step", .. })
        ));
        let bad_turn = format!(r#"{{{start}, "macro": {{"step": 1, "turn": 0, "actions": []}}}}"#);
        assert!(matches!(
            Trajectory::from_json(&bad_turn),
            Err(TrajectoryError::Invalid { field: "turn", .. })
        ));
        let unknown = format!(
            r#"{{{start}, "macro": {{"step": 1, "turn": 1, "actions": ["forward", "moonwalk"]}}}}"#
        );
        let e = Trajectory::from_json(&unknown).unwrap_err();
        assert!(e.to_string().contains("moonwalk"), "{e}");
        let huge = format!(r#"{{{start}, "path": {{"waypoints": [[1e9, 0]], "step": 1e-6}}}}"#);
        assert!(Trajectory::from_json(&huge).is_err());
        let noise = format!(
            r#"{{{start}, "path": {{"waypoints": [], "step": 1}}, "odometry": {{"sigma_d": -1, "sigma_theta": 0}}}}"#
        );
        assert!(Trajectory::from_json(&noise).is_err());
    }

    #[test]
    fn empty_plans_give_no_scans() {
        let t = Trajectory::from_json(
            r#"{"start": {"x": 0, "y": 0, "theta": 0}, "macro": {"step": 1, "turn": 1, "actions": []}}"#,
        )
        .unwrap();
        assert_eq!(t.scan_count(), 0);
    }
}
