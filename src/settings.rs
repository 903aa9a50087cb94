//! One settings schema (issue #34): the config file's sections and keys, the command line's
//! flags and the batch's sweep keys are all this tree. A config file deserialises into a
//! [`Settings`], the flags make another, and the later overrides the earlier
//! ([`Settings::overlay`]); a sweep sets one key of it ([`Settings::set`]). The planner's
//! [`HacoConfig`] and a run's [`JobOptions`] are read from the result, in one place each.
//!
//! ```
//! use antnav::settings::Settings;
//! let file: Settings = toml::from_str("[planner]\nants = 20\n[controller]\ncruise_speed = 0.5")?;
//! let mut flags = Settings::default();
//! flags.planner.seed = Some(7);
//! let settings = file.overlay(&flags);
//! let config = settings.plan_config()?;
//! assert_eq!((config.ants, config.seed), (20, 7));
//! assert_eq!(settings.job_options()?.cruise_speed, Some(0.5));
//! // A key no section has is refused with its full path.
//! let e = Settings::default().set("planner.antz", &serde_json::json!(3)).unwrap_err();
//! assert!(e.contains("antz"), "{e}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{Error, Result};
use crate::math::Vec2;
use crate::named::{Named, named_enum};
use crate::planner::haco::{Algo, AreaShape, ChoiceRule, Heuristic};
use crate::planner::{HacoConfig, Moves};
use crate::runs::job::JobOptions;
use crate::runs::scenario::Replan;
use crate::sim::SimConfig;

named_enum! {
    /// A named set of planner settings that the other settings override.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Preset {
        /// The paper's settings: forward3, its choice rule, eta = 1, rho = 0.9, 10 ants of
        /// which 5 random, 40 iterations.
        Paper = "paper",
    }
}

/// Every setting, by section; a field left `None` is not given (the layer below, or the
/// default, holds).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// `[planner]`: the colony and the baselines.
    pub planner: PlannerSettings,
    /// `[robot]`: the robot's disc or footprint and the grid it is planned on.
    pub robot: RobotSettings,
    /// `[controller]`: pure pursuit.
    pub controller: ControllerSettings,
    /// `[sim]`: the simulation.
    pub sim: SimSettings,
}

/// `[planner]`: the flags of the same names (`ants` is `--ants`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct PlannerSettings {
    #[serde(with = "by_name")]
    pub algo: Option<Algo>,
    pub ants: Option<usize>,
    pub random_ants: Option<usize>,
    pub iterations: Option<usize>,
    pub time_limit: Option<f64>,
    /// 0: every iteration.
    pub patience: Option<usize>,
    pub refine: Option<bool>,
    pub corridor_candidate: Option<bool>,
    pub seed: Option<u64>,
    /// `[x, y]`.
    pub start: Option<[f64; 2]>,
    /// `[x, y]`.
    pub goal: Option<[f64; 2]>,
    #[serde(with = "by_name")]
    pub moves: Option<Moves>,
    #[serde(with = "by_name")]
    pub preset: Option<Preset>,
    #[serde(with = "by_name")]
    pub choice: Option<ChoiceRule>,
    #[serde(with = "by_name")]
    pub area: Option<AreaShape>,
    /// Degrees.
    pub opening: Option<f64>,
    pub rho: Option<f64>,
    pub tau0: Option<f64>,
    pub alpha: Option<f64>,
    pub beta: Option<f64>,
    #[serde(with = "by_name")]
    pub heuristic: Option<Heuristic>,
    pub max_steps: Option<usize>,
}

/// `[robot]`: overrides of the world file's `[robot]` and `cell`. A robot is a disc
/// (`radius`) or an outline (`footprint`, padded by `footprint_padding`), not both: either
/// replaces the world's disc or footprint, and a layer that gives one drops the other from
/// the layers under it ([`Settings::overlay`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct RobotSettings {
    pub radius: Option<f64>,
    pub safety: Option<f64>,
    pub cell: Option<f64>,
    /// The outline in the robot's frame (x forward, y left): `[[x, y], ...]` or Nav2's
    /// string form `"[[x, y], ...]"`.
    pub footprint: Option<Outline>,
    /// Nav2's `footprint_padding`: each corner moved out by this in x and y.
    pub footprint_padding: Option<f64>,
    /// Issue #36: the drive, `diff`, `ackermann` or `omni`, and its keys (the world file's
    /// `[robot]` keys of the same names, read by [`crate::world::DriveKeys::apply`]).
    #[serde(with = "by_name")]
    pub drive: Option<crate::world::DriveKind>,
    pub axle_distance: Option<f64>,
    pub max_steer_deg: Option<f64>,
    pub min_turning_radius: Option<f64>,
    pub steer_rate_deg: Option<f64>,
    pub max_speed: Option<f64>,
    pub max_accel: Option<f64>,
    pub reverse: Option<bool>,
    #[serde(with = "by_name")]
    pub steer_axle: Option<crate::world::SteerAxle>,
    pub max_lateral_speed: Option<f64>,
    pub max_turn_rate_deg: Option<f64>,
    /// Degrees counter-clockwise from +x.
    pub start_heading_deg: Option<f64>,
    /// Degrees counter-clockwise from +x; a car's plan ends facing it.
    pub goal_heading_deg: Option<f64>,
}

/// A footprint's corners as given (`robot.footprint`), before the polygon is checked: a
/// list of `[x, y]`, or Nav2's string form of one, read into the list.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Outline(pub Vec<[f64; 2]>);

impl Outline {
    /// Nav2's string form, `"[[x, y], ...]"` (spaces and a trailing comma allowed).
    pub fn parse(text: &str) -> std::result::Result<Outline, String> {
        let points = crate::world::parse_points(text)?;
        Ok(Outline(points.iter().map(|p| [p.x, p.y]).collect()))
    }

    /// The footprint of these corners padded by `padding` (the polygon checked: see
    /// [`Footprint::polygon`](crate::world::Footprint::polygon)).
    pub fn footprint(&self, padding: f64) -> std::result::Result<crate::world::Footprint, String> {
        let points: Vec<Vec2> = self.0.iter().map(|&[x, y]| Vec2::new(x, y)).collect();
        crate::world::Footprint::polygon(&points, padding)
    }
}

/// Nav2's form, `[[x, y], [x, y], ...]`, each number as Rust prints it (shortest form).
impl std::fmt::Display for Outline {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pairs: Vec<String> = self.0.iter().map(|[x, y]| format!("[{x}, {y}]")).collect();
        write!(f, "[{}]", pairs.join(", "))
    }
}

impl<'de> Deserialize<'de> for Outline {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Given {
            Points(Vec<[f64; 2]>),
            Text(String),
        }
        match Given::deserialize(d).map_err(|_| {
            serde::de::Error::custom(
                "expected a footprint: a list of [x, y] points or Nav2's string \"[[x, y], ...]\"",
            )
        })? {
            Given::Points(p) => Ok(Outline(p)),
            Given::Text(t) => Outline::parse(&t).map_err(serde::de::Error::custom),
        }
    }
}

/// `[controller]`: pure pursuit.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct ControllerSettings {
    pub lookahead: Option<f64>,
    pub cruise_speed: Option<f64>,
    pub goal_tolerance: Option<f64>,
}

/// `[sim]`: the simulation.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct SimSettings {
    pub dt: Option<f64>,
    pub max_time: Option<f64>,
    pub stop_on_collision: Option<bool>,
    pub stall_time: Option<f64>,
    pub jitter: Option<f64>,
    #[serde(with = "by_name")]
    pub replan: Option<Replan>,
}

/// A section's `overlay`, field by field: the struct literal names every field, so a field
/// added to a section and not here does not compile. (Not through JSON: a NaN, which a
/// flag's check must see to refuse, would become null there.)
macro_rules! layered {
    ($t:ty { $($f:ident),* $(,)? }) => {
        impl $t {
            /// These settings with every one `over` gives replaced by its.
            pub fn overlay(&self, over: &Self) -> Self {
                Self { $($f: pick(&over.$f, &self.$f),)* }
            }
        }
    };
}

/// The setting `over` gives, else the one under it.
fn pick<T: Clone>(over: &Option<T>, under: &Option<T>) -> Option<T> {
    over.as_ref().or(under.as_ref()).cloned()
}

layered!(PlannerSettings {
    algo,
    ants,
    random_ants,
    iterations,
    time_limit,
    patience,
    refine,
    corridor_candidate,
    seed,
    start,
    goal,
    moves,
    preset,
    choice,
    area,
    opening,
    rho,
    tau0,
    alpha,
    beta,
    heuristic,
    max_steps,
});
layered!(RobotSettings {
    radius,
    safety,
    cell,
    footprint,
    footprint_padding,
    drive,
    axle_distance,
    max_steer_deg,
    min_turning_radius,
    steer_rate_deg,
    max_speed,
    max_accel,
    reverse,
    steer_axle,
    max_lateral_speed,
    max_turn_rate_deg,
    start_heading_deg,
    goal_heading_deg,
});
layered!(ControllerSettings {
    lookahead,
    cruise_speed,
    goal_tolerance
});
layered!(SimSettings {
    dt,
    max_time,
    stop_on_collision,
    stall_time,
    jitter,
    replan
});

/// A named setting as its name ([`Named`]), in files and reports alike.
mod by_name {
    use super::*;

    pub fn serialize<S: Serializer, T: Named>(
        v: &Option<T>,
        s: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        match v {
            Some(v) => s.serialize_some(v.name()),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>, T: Named>(
        d: D,
    ) -> std::result::Result<Option<T>, D::Error> {
        let Some(name) = Option::<String>::deserialize(d)? else {
            return Ok(None);
        };
        T::from_name(&name).map(Some).ok_or_else(|| {
            let names: Vec<&str> = T::VALUES.iter().map(|v| v.1).collect();
            serde::de::Error::custom(format!(
                "expected one of {}, got \"{name}\"",
                names.join(", ")
            ))
        })
    }
}

/// What a key's value must be (a config file's value is checked against it, naming the
/// key, what was expected and what was got, before it is read).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `true` or `false`.
    Bool,
    /// A whole number >= 0.
    Count,
    /// A finite number.
    Number,
    /// One of the setting's names (`algo = "haco"`).
    Name,
    /// `[x, y]`, both finite.
    Point,
    /// A footprint: a list of `[x, y]` or Nav2's string `"[[x, y], ...]"`, a simple polygon.
    Outline,
}

use Kind::{Bool, Count, Name, Number, Point};

/// Every key of every section and its kind: the schema as a table, for messages and for
/// the sweep's check. A test holds it to [`Settings`]' own fields, so it cannot drift.
pub const KEYS: &[(&str, &[(&str, Kind)])] = &[
    (
        "planner",
        &[
            ("algo", Name),
            ("ants", Count),
            ("random_ants", Count),
            ("iterations", Count),
            ("time_limit", Number),
            ("patience", Count),
            ("refine", Bool),
            ("corridor_candidate", Bool),
            ("seed", Count),
            ("start", Point),
            ("goal", Point),
            ("moves", Name),
            ("preset", Name),
            ("choice", Name),
            ("area", Name),
            ("opening", Number),
            ("rho", Number),
            ("tau0", Number),
            ("alpha", Number),
            ("beta", Number),
            ("heuristic", Name),
            ("max_steps", Count),
        ],
    ),
    (
        "robot",
        &[
            ("radius", Number),
            ("safety", Number),
            ("cell", Number),
            ("footprint", Kind::Outline),
            ("footprint_padding", Number),
            ("drive", Name),
            ("axle_distance", Number),
            ("max_steer_deg", Number),
            ("min_turning_radius", Number),
            ("steer_rate_deg", Number),
            ("max_speed", Number),
            ("max_accel", Number),
            ("reverse", Bool),
            ("steer_axle", Name),
            ("max_lateral_speed", Number),
            ("max_turn_rate_deg", Number),
            ("start_heading_deg", Number),
            ("goal_heading_deg", Number),
        ],
    ),
    (
        "controller",
        &[
            ("lookahead", Number),
            ("cruise_speed", Number),
            ("goal_tolerance", Number),
        ],
    ),
    (
        "sim",
        &[
            ("dt", Number),
            ("max_time", Number),
            ("stop_on_collision", Bool),
            ("stall_time", Number),
            ("jitter", Number),
            ("replan", Name),
        ],
    ),
];

/// The names a [`Kind::Name`] key takes.
pub fn names_of(key: &str) -> Vec<&'static str> {
    fn names<T: Named>() -> Vec<&'static str> {
        T::VALUES.iter().map(|v| v.1).collect()
    }
    match key {
        "algo" => names::<Algo>(),
        "moves" => names::<Moves>(),
        "preset" => names::<Preset>(),
        "choice" => names::<ChoiceRule>(),
        "area" => names::<AreaShape>(),
        "heuristic" => names::<Heuristic>(),
        "replan" => names::<Replan>(),
        "drive" => names::<crate::world::DriveKind>(),
        "steer_axle" => names::<crate::world::SteerAxle>(),
        _ => Vec::new(),
    }
}

/// Shortest time step a run takes: below it a minute's run is over half a million steps.
pub const MIN_DT: f64 = 1e-4;

impl Settings {
    /// These settings with every one `over` gives replaced by its (a flag over a file's key).
    pub fn overlay(&self, over: &Settings) -> Settings {
        Settings {
            planner: self.planner.overlay(&over.planner),
            robot: {
                // One shape per robot: a layer's radius drops the footprint under it, and its
                // footprint the radius (the padding stays with a footprint).
                let mut under = self.robot.clone();
                let o = &over.robot;
                if o.radius.is_some() && o.footprint.is_none() {
                    (under.footprint, under.footprint_padding) = (None, None);
                }
                if o.footprint.is_some() && o.radius.is_none() {
                    under.radius = None;
                }
                // A car's turning is one of two keys: a layer's drops the other under it.
                if o.max_steer_deg.is_some() {
                    under.min_turning_radius = None;
                }
                if o.min_turning_radius.is_some() {
                    under.max_steer_deg = None;
                }
                under.overlay(o)
            },
            controller: self.controller.overlay(&over.controller),
            sim: self.sim.overlay(&over.sim),
        }
    }

    /// Set `section.key` (a sweep's key) to `value`; `Err` names the key and says what is
    /// wrong (no such key, a value of the wrong kind).
    pub fn set(&mut self, key: &str, value: &serde_json::Value) -> std::result::Result<(), String> {
        let Some((section, name)) = key.split_once('.') else {
            return Err(format!("{key}: expected section.key (planner.ants)"));
        };
        let one: Settings = serde_json::from_value(serde_json::json!({ section: { name: value } }))
            .map_err(|e| format!("{key}: {e}"))?;
        *self = self.overlay(&one);
        Ok(())
    }

    /// The planner's settings: the defaults or the preset, then every setting given,
    /// checked (the messages name the flags).
    pub fn plan_config(&self) -> Result<HacoConfig> {
        let p = &self.planner;
        let mut c = match p.preset {
            Some(Preset::Paper) => HacoConfig::paper(),
            None => HacoConfig::default(),
        };
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(v) = p.$f { c.$f = v; } )* };
        }
        set!(
            algo,
            ants,
            random_ants,
            iterations,
            seed,
            moves,
            choice,
            area,
            rho,
            tau0,
            alpha,
            beta,
            heuristic
        );
        if let Some(v) = p.opening {
            c.opening_deg = v;
        }
        c.time_limit = p.time_limit.or(c.time_limit);
        if let Some(n) = p.patience {
            c.patience = (n > 0).then_some(n);
        }
        c.refine = p.refine.or(c.refine);
        c.corridor_candidate = p.corridor_candidate.or(c.corridor_candidate);
        c.max_steps = p.max_steps.or(c.max_steps);
        check_plan(&c)?;
        Ok(c)
    }

    /// A run's options: the planner's ([`Settings::plan_config`]), the robot's overrides,
    /// the controller's and the simulation's, checked. No given path; start and goal as
    /// points where `[planner]` gives them.
    pub fn job_options(&self) -> Result<JobOptions> {
        let (c, s) = (&self.controller, &self.sim);
        let sim = SimConfig {
            dt: s.dt.unwrap_or(1.0 / 60.0),
            max_time: s.max_time,
            stop_on_collision: s.stop_on_collision.unwrap_or(false),
            stall_time: s.stall_time.unwrap_or(crate::sim::DEFAULT_STALL_TIME),
            ..SimConfig::default()
        };
        check_sim_times(sim.dt, sim.max_time)?;
        let jitter = s.jitter.unwrap_or(0.0);
        if !(jitter >= 0.0 && jitter.is_finite()) {
            return Err(Error::input(format!(
                "--jitter: must be a finite distance >= 0, got {jitter}"
            )));
        }
        if sim.stall_time.is_nan() || sim.stall_time <= 0.0 {
            return Err(Error::input(format!(
                "--stall-time: must be > 0 seconds, got {}",
                sim.stall_time
            )));
        }
        for (flag, v) in [
            ("--lookahead", c.lookahead),
            ("--cruise-speed", c.cruise_speed),
            ("--goal-tolerance", c.goal_tolerance),
        ] {
            if let Some(x) = v
                && !(x > 0.0 && x.is_finite())
            {
                return Err(Error::input(format!("{flag}: must be > 0, got {x}")));
            }
        }
        let point =
            |p: Option<[f64; 2]>| p.map(|[x, y]| crate::maps::Endpoint::Point(Vec2::new(x, y)));
        Ok(JobOptions {
            config: self.plan_config()?,
            start: point(self.planner.start),
            goal: point(self.planner.goal),
            sim,
            replan: s.replan.unwrap_or(Replan::Warm),
            jitter,
            path: None,
            lookahead: c.lookahead,
            cruise_speed: c.cruise_speed,
            goal_tolerance: c.goal_tolerance,
            radius: self.robot.radius,
            safety: self.robot.safety,
            cell: self.robot.cell,
            footprint: self.robot.footprint()?,
            drive: self.robot.drive_keys(),
        })
    }
}

impl RobotSettings {
    /// The headings and drive keys these settings give (issue #36), as the world file's
    /// `[robot]` gives them ([`crate::world::DriveKeys::apply_to`]).
    pub fn drive_keys(&self) -> crate::world::DriveKeys {
        crate::world::DriveKeys {
            drive: self.drive,
            axle_distance: self.axle_distance,
            max_steer_deg: self.max_steer_deg,
            min_turning_radius: self.min_turning_radius,
            steer_rate_deg: self.steer_rate_deg,
            max_speed: self.max_speed,
            max_accel: self.max_accel,
            reverse: self.reverse,
            steer_axle: self.steer_axle,
            max_lateral_speed: self.max_lateral_speed,
            max_turn_rate_deg: self.max_turn_rate_deg,
            start_heading_deg: self.start_heading_deg,
            goal_heading_deg: self.goal_heading_deg,
        }
    }

    /// The footprint these settings give, padded and checked (`None`: the robot is the
    /// world's, or the disc `radius` gives). Refused: a radius and a footprint together, a
    /// padding without a footprint, a footprint that is no simple polygon; the messages name
    /// the flags.
    pub fn footprint(&self) -> Result<Option<crate::world::Footprint>> {
        let Some(outline) = &self.footprint else {
            if let Some(p) = self.footprint_padding {
                return Err(Error::input(format!(
                    "--footprint-padding {p}: pads a footprint; give --footprint (robot.footprint) \
                     too, or grow --radius"
                )));
            }
            return Ok(None);
        };
        if let Some(r) = self.radius {
            return Err(Error::input(format!(
                "--radius {r} and --footprint: give either a radius (a round robot) or a \
                 footprint, not both"
            )));
        }
        let padding = self.footprint_padding.unwrap_or(0.0);
        if !(0.0..=crate::world::file::MAX_LENGTH).contains(&padding) {
            return Err(Error::input(format!(
                "--footprint-padding: must be a finite number >= 0, got {padding}"
            )));
        }
        outline
            .footprint(padding)
            .map(Some)
            .map_err(|why| Error::input(format!("--footprint: {why}")))
    }
}

/// Sanity bounds on colony sizes: far beyond any useful run, well before memory runs out
/// (one convergence record per iteration is kept for the JSON).
const MAX_ANTS: usize = 100_000;
const MAX_ITERATIONS: usize = 1_000_000;

/// The planner settings a plan refuses, named by their flags.
fn check_plan(c: &HacoConfig) -> Result<()> {
    let bad = |what: String| Err(Error::input(what));
    if c.ants == 0 {
        return bad("--ants: must be at least 1".into());
    }
    if c.ants > MAX_ANTS {
        return bad(format!("--ants: at most {MAX_ANTS}, got {}", c.ants));
    }
    if c.iterations > MAX_ITERATIONS {
        return bad(format!(
            "--iterations: at most {MAX_ITERATIONS}, got {}",
            c.iterations
        ));
    }
    for (v, flag) in [(c.alpha, "--alpha"), (c.beta, "--beta")] {
        if !(v >= 0.0 && v.is_finite()) {
            return bad(format!("{flag}: must be a finite number >= 0, got {v}"));
        }
    }
    if c.random_ants > c.ants && c.algo == Algo::Haco {
        return bad(format!(
            "--random-ants: {} is more than --ants {}",
            c.random_ants, c.ants
        ));
    }
    if !(c.rho > 0.0 && c.rho <= 1.0) {
        return bad(format!("--rho: must be in (0, 1], got {}", c.rho));
    }
    if !(c.tau0 > 0.0 && c.tau0.is_finite()) {
        return bad(format!("--tau0: must be > 0, got {}", c.tau0));
    }
    if !(c.opening_deg > 0.0 && c.opening_deg <= 360.0) {
        return bad(format!(
            "--opening: must be in (0, 360], got {}",
            c.opening_deg
        ));
    }
    if let Some(t) = c.time_limit
        && !(t > 0.0 && t.is_finite())
    {
        return bad(format!("--time-limit: must be > 0, got {t}"));
    }
    Ok(())
}

/// `--dt` and `--max-time`, as a run takes them.
pub fn check_sim_times(dt: f64, max_time: Option<f64>) -> Result<()> {
    if !(dt.is_finite() && (MIN_DT..=1.0).contains(&dt)) {
        return Err(Error::input(format!(
            "--dt: must be between {MIN_DT} and 1 seconds, got {dt}"
        )));
    }
    if let Some(m) = max_time
        && !(m > 0.0 && m.is_finite())
    {
        return Err(Error::input(format!("--max-time: must be > 0, got {m}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A value of each key's kind.
    fn example(kind: Kind, key: &str) -> serde_json::Value {
        match kind {
            Bool => serde_json::json!(true),
            Count => serde_json::json!(3),
            Number => serde_json::json!(0.5),
            Name => serde_json::json!(names_of(key)[0]),
            Point => serde_json::json!([1.0, 2.0]),
            Kind::Outline => serde_json::json!("[[1, 1], [-1, 1], [-1, -1], [1, -1]]"),
        }
    }

    /// The table and the tree name the same keys: every key of the table sets a field,
    /// and a tree with every field set has no key the table lacks.
    #[test]
    fn the_key_table_is_the_schema() {
        let mut all = Settings::default();
        for (section, keys) in KEYS {
            for &(key, kind) in *keys {
                let path = format!("{section}.{key}");
                let before = all.clone();
                all.set(&path, &example(kind, key))
                    .unwrap_or_else(|e| panic!("{e}"));
                assert_ne!(before, all, "{path} set nothing");
                assert!(!names_of(key).is_empty() || kind != Name, "{path}");
            }
        }
        // The footprint, set after the radius, replaced it (one shape per robot); the
        // turning radius, the steering angle (a car turns by one of the two).
        assert_eq!(all.robot.radius, None);
        all.robot.radius = Some(0.5);
        assert_eq!(all.robot.max_steer_deg, None);
        all.robot.max_steer_deg = Some(30.0);
        let v = serde_json::to_value(&all).unwrap();
        for (section, keys) in v.as_object().unwrap() {
            for (key, value) in keys.as_object().unwrap() {
                assert!(!value.is_null(), "{section}.{key} is not in KEYS");
            }
        }
    }

    #[test]
    fn a_layer_overrides_only_what_it_gives_and_bad_keys_are_named() {
        let mut file = Settings::default();
        file.set("planner.ants", &serde_json::json!(20)).unwrap();
        file.set("sim.dt", &serde_json::json!(0.02)).unwrap();
        let mut flags = Settings::default();
        flags.set("planner.ants", &serde_json::json!(30)).unwrap();
        let s = file.overlay(&flags);
        assert_eq!((s.planner.ants, s.sim.dt), (Some(30), Some(0.02)));
        for (key, value, says) in [
            ("planner.antz", serde_json::json!(1), "antz"),
            ("rover.ants", serde_json::json!(1), "rover"),
            ("planner.ants", serde_json::json!("many"), "ants"),
            ("planner.algo", serde_json::json!("dijkstra"), "haco"),
            ("ants", serde_json::json!(1), "section.key"),
        ] {
            let e = Settings::default().set(key, &value).unwrap_err();
            assert!(e.contains(says), "{key}: {e}");
        }
        // The settings are checked where they are read.
        let zero = Settings::default().overlay(&{
            let mut s = Settings::default();
            s.planner.ants = Some(0);
            s
        });
        assert!(
            zero.plan_config()
                .unwrap_err()
                .to_string()
                .contains("--ants")
        );
    }

    /// A value of each key other than its default, for the test below.
    fn other(kind: Kind, key: &str) -> serde_json::Value {
        match (kind, key) {
            (Name, _) => unreachable!("named keys try each of their names"),
            (Bool, "stop_on_collision") => serde_json::json!(true),
            (Bool, _) => serde_json::json!(false),
            (Count, "random_ants") => serde_json::json!(1),
            (Count, "patience") => serde_json::json!(0),
            (Count, _) => serde_json::json!(7),
            (Number, "rho") => serde_json::json!(0.5),
            (Number, "opening") => serde_json::json!(90.0),
            (Number, "dt") => serde_json::json!(0.01),
            (Number, _) => serde_json::json!(0.25),
            (Point, _) => serde_json::json!([1.5, 2.5]),
            (Kind::Outline, _) => serde_json::json!([[1, 0.5], [-1, 0.5], [-1, -0.5], [1, -0.5]]),
        }
    }

    /// Every key reaches what it sets: a planner key the planner's settings, any other key
    /// a run's options. A key that `plan_config` or `job_options` dropped would leave them
    /// as the defaults are, and fail here.
    #[test]
    fn every_key_reaches_the_options() {
        let plain = Settings::default();
        let (config, opts) = (plain.plan_config().unwrap(), plain.job_options().unwrap());
        let shown = |o: &JobOptions| format!("{o:?}");
        for (section, keys) in KEYS {
            for &(key, kind) in *keys {
                // A named key: any of its names other than the default's.
                let values: Vec<serde_json::Value> = match kind {
                    Name => names_of(key).iter().map(|n| serde_json::json!(n)).collect(),
                    _ => vec![other(kind, key)],
                };
                let changed = values.iter().any(|v| {
                    let mut s = Settings::default();
                    // A padding pads a footprint: against the footprint alone.
                    let mut plain = opts.clone();
                    if key == "footprint_padding" {
                        let square = other(Kind::Outline, "footprint");
                        s.set("robot.footprint", &square).unwrap();
                        plain = s.job_options().unwrap();
                    }
                    s.set(&format!("{section}.{key}"), v).unwrap();
                    match (*section, key) {
                        // The preset and the start/goal reach the options, not the colony.
                        ("planner", "start" | "goal") => {
                            shown(&s.job_options().unwrap()) != shown(&opts)
                        }
                        ("planner", _) => {
                            let c = s.plan_config().unwrap();
                            serde_json::to_value(&c).unwrap()
                                != serde_json::to_value(&config).unwrap()
                        }
                        _ => shown(&s.job_options().unwrap()) != shown(&plain),
                    }
                });
                assert!(changed, "{section}.{key} changed nothing");
            }
        }
    }

    #[test]
    fn a_nan_given_is_kept_for_its_check_to_refuse() {
        let mut flags = Settings::default();
        flags.planner.alpha = Some(f64::NAN);
        let s = Settings::default().overlay(&flags);
        assert!(s.planner.alpha.unwrap().is_nan());
        assert!(s.plan_config().unwrap_err().to_string().contains("--alpha"));
    }

    #[test]
    fn a_layers_shape_replaces_the_one_under_it_and_both_in_one_are_refused() {
        let square = serde_json::json!("[[1, 1], [-1, 1], [-1, -1], [1, -1]]");
        let mut file = Settings::default();
        file.set("robot.footprint", &square).unwrap();
        file.set("robot.footprint_padding", &serde_json::json!(0.1))
            .unwrap();
        let fp = file.job_options().unwrap().footprint.unwrap();
        assert_eq!(fp.outline().len(), 4);
        assert!((fp.circumscribed_radius() - 1.1 * 2f64.sqrt()).abs() < 1e-12);
        // A radius over it: the disc, the padding gone with the footprint.
        let mut flags = Settings::default();
        flags.robot.radius = Some(0.3);
        let s = file.overlay(&flags);
        assert_eq!(
            (s.robot.radius, s.job_options().unwrap().footprint),
            (Some(0.3), None)
        );
        // And a footprint over a radius.
        let s = flags.overlay(&file);
        assert!(s.robot.radius.is_none() && s.job_options().unwrap().footprint.is_some());
        // Both in one layer; a padding alone; a bad polygon.
        let mut both = file.clone();
        both.robot.radius = Some(0.3);
        let e = both.job_options().unwrap_err().to_string();
        assert!(e.contains("--radius") && e.contains("--footprint"), "{e}");
        let mut pad = Settings::default();
        pad.robot.footprint_padding = Some(0.1);
        let e = pad.job_options().unwrap_err().to_string();
        assert!(e.contains("--footprint-padding"), "{e}");
        let e = Settings::default()
            .set("robot.footprint", &serde_json::json!("[[0, 0], [1"))
            .unwrap_err();
        assert!(e.contains("robot.footprint"), "{e}");
        let mut line = Settings::default();
        line.set(
            "robot.footprint",
            &serde_json::json!([[0, 0], [1, 0], [2, 0]]),
        )
        .unwrap();
        let e = line.job_options().unwrap_err().to_string();
        assert!(e.starts_with("--footprint:"), "{e}");
    }

    #[test]
    fn the_preset_is_overridden_by_the_settings_given() {
        let mut s = Settings::default();
        s.set("planner.preset", &serde_json::json!("paper"))
            .unwrap();
        s.set("planner.beta", &serde_json::json!(3.0)).unwrap();
        let c = s.plan_config().unwrap();
        assert_eq!(c.moves, HacoConfig::paper().moves);
        assert_eq!(c.beta, 3.0);
    }
}
