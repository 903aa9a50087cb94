//! Batch runs: every (input, seed) pair headless and in parallel, one JSON line per run,
//! resumable, shardable, with a summary per input (issue #5).

use std::collections::{BTreeMap, HashSet};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::runs::job::{self, JobOptions};

/// One line of `results.jsonl`. The keys named in issue #5 are a contract.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RunRecord {
    /// The input as named on the command line.
    pub input: String,
    /// Seed of the run: the planner's, and the jitter's.
    pub seed: u64,
    /// Whether the robot drove to the goal.
    pub reached_goal: bool,
    /// Number of collisions.
    pub collisions: usize,
    /// Length of the first plan (null: no path).
    pub length: Option<f64>,
    /// Wall time of all planning in the run (the first plan and every replan, grids included),
    /// ms; 0 for an error.
    pub plan_ms: f64,
    /// Number of replans.
    pub replans: usize,
    /// How the run ended: an [`EndReason`](crate::sim::EndReason) name, `no_path` when there
    /// was nothing to drive, `error` when the run could not be done.
    pub end_reason: String,
    /// Simulated time at the end, seconds; null when nothing was driven.
    pub time_s: Option<f64>,
    /// Distance driven, world units; null when nothing was driven.
    pub distance: Option<f64>,
    /// Smallest distance from the robot centre to an obstacle or border over the drive, world
    /// units ([`SimOutcome::min_clearance`](crate::sim::SimOutcome::min_clearance)); null when
    /// nothing was driven.
    pub min_clearance: Option<f64>,
    /// The batch's obstacle jitter ([`JobOptions::jitter`]), world units.
    pub jitter: f64,
    /// Why the run could not be done (bad input after jitter, say).
    pub error: Option<String>,
    /// What the result depends on besides the seed (issue #12): resume reuses a record only
    /// when all three match the batch being run. Absent in records of older versions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub antnav_version: Option<String>,
    /// SHA-256 of the input's content, with the file it names (a scenario's world, a ROS map's
    /// image).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub input_sha256: Option<String>,
    /// SHA-256 of the batch's settings ([`Provenance::settings`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings_sha256: Option<String>,
    /// The swept settings of this run (`batch --sweep`), e.g. `{"robot.radius": 0.3}`;
    /// absent without sweeps.
    #[serde(default, skip_serializing_if = "Params::is_empty")]
    pub params: Params,
    /// The command that replays this run alone (`antnav simulate` with the batch's flags,
    /// the run's seed and swept values, a picture and the trajectory); absent in records of
    /// older versions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replay: Option<String>,
    /// Mistakes that did not stop the run ([`job::JobResult::warnings`]); absent when none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// Swept settings by `section.key`, in key order.
pub type Params = BTreeMap<String, serde_json::Value>;

/// The params as one label: `robot.radius=0.3 planner.ants=10` (empty without sweeps).
pub fn params_label(p: &Params) -> String {
    p.iter()
        .map(|(k, v)| match v {
            serde_json::Value::String(s) => format!("{k}={s}"),
            other => format!("{k}={other}"),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

impl RunRecord {
    /// The record without wall-clock figures, for comparing runs.
    pub fn without_timing(&self) -> RunRecord {
        RunRecord {
            plan_ms: 0.0,
            ..self.clone()
        }
    }
}

/// Run one (input, seed) pair.
pub fn run_one(input: &Path, seed: u64, base: &JobOptions) -> RunRecord {
    let mut opts = base.clone();
    opts.config.seed = seed;
    let name = input.to_string_lossy().into_owned();
    match job::run(input, &opts) {
        Ok(j) => {
            let o = j.outcome.as_ref();
            RunRecord {
                input: name,
                seed,
                reached_goal: o.is_some_and(|o| o.reached_goal),
                collisions: o.map_or(0, |o| o.collisions.len()),
                length: j.plan.length,
                plan_ms: j.plan.plan_ms + j.replans.iter().map(|r| r.plan_ms).sum::<f64>(),
                replans: j.replans.len(),
                end_reason: o.map_or("no_path".into(), |o| o.end_reason.name().into()),
                time_s: o.map(|o| o.time_s),
                distance: o.map(|o| o.distance),
                min_clearance: o.map(|o| o.min_clearance),
                jitter: base.jitter,
                error: None,
                antnav_version: None,
                input_sha256: None,
                settings_sha256: None,
                params: Params::new(),
                warnings: j.warnings.clone(),
                replay: None,
            }
        }
        Err(e) => RunRecord {
            input: name,
            seed,
            reached_goal: false,
            collisions: 0,
            length: None,
            plan_ms: 0.0,
            replans: 0,
            end_reason: "error".into(),
            time_s: None,
            distance: None,
            min_clearance: None,
            jitter: base.jitter,
            error: Some(e.to_string()),
            antnav_version: None,
            input_sha256: None,
            settings_sha256: None,
            params: Params::new(),
            warnings: Vec::new(),
            replay: None,
        },
    }
}

/// What a batch's results depend on: antnav's version, every setting, and each input's
/// content (a scenario's with its world file's, a ROS map's with its image's).
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The antnav version that ran the batch.
    pub antnav_version: String,
    /// Every setting of the runs but the seed, as one canonical JSON object.
    pub settings: serde_json::Value,
    /// SHA-256 of `settings` as compact JSON.
    pub settings_sha256: String,
    /// Input (as named on the command line) -> SHA-256 of its content.
    pub inputs: BTreeMap<String, String>,
}

pub(crate) fn sha256_hex(parts: &[&[u8]]) -> String {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    for p in parts {
        h.update((p.len() as u64).to_le_bytes());
        h.update(p);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// Every setting of `opts` but the seed, as canonical JSON (object keys sorted).
pub fn settings_json(opts: &JobOptions) -> serde_json::Value {
    let mut config = opts.config.clone();
    config.seed = 0;
    // A point as [x, y] (as before cells could be given: the same settings keep their
    // hash), a cell as {"cell": [column, row from the top]}.
    let xy = |v: Option<crate::maps::Endpoint>| {
        v.map(|e| match e {
            crate::maps::Endpoint::Point(v) => serde_json::json!([v.x, v.y]),
            crate::maps::Endpoint::Cell { col, row } => serde_json::json!({"cell": [col, row]}),
        })
    };
    let v = serde_json::json!({
        "planner": config,
        "start": xy(opts.start),
        "goal": xy(opts.goal),
        "sim": opts.sim,
        "replan": opts.replan,
        "jitter": opts.jitter,
        "path": opts.path.as_ref().map(|p| p.iter().map(|v| [v.x, v.y]).collect::<Vec<_>>()),
        "lookahead": opts.lookahead,
        "cruise_speed": opts.cruise_speed,
        "goal_tolerance": opts.goal_tolerance,
        "radius": opts.radius,
        "safety": opts.safety,
        "cell": opts.cell,
    });
    // A footprint only where given: a disc batch's settings, and their hash, stay as they
    // were; a resume with another footprint is told apart.
    let mut v = v;
    if let (Some(fp), Some(map)) = (&opts.footprint, v.as_object_mut()) {
        map.insert(
            "footprint".into(),
            serde_json::json!({"outline": fp.to_pairs(), "padding": fp.padding()}),
        );
    }
    // Through a string and back: every number as serde_json writes it, so a settings file
    // read back compares equal to the settings it was written from.
    serde_json::from_str(&v.to_string()).unwrap_or(v)
}

/// The bytes an input's runs depend on: its own, and the files it names.
fn input_sha256(input: &Path) -> Result<String> {
    let own = crate::input::read_text(input)?;
    let named = |key: &str| -> Option<PathBuf> {
        let rel = match crate::maps::kind_of(input) {
            crate::maps::InputKind::Ros => {
                let y: serde_yaml_ng::Value = serde_yaml_ng::from_str(&own).ok()?;
                y.get(key)?.as_str()?.to_owned()
            }
            _ => {
                let t: toml::Table = own.parse().ok()?;
                t.get(key)?.as_str()?.to_owned()
            }
        };
        Some(input.parent().unwrap_or(Path::new(".")).join(rel))
    };
    let other = match crate::maps::kind_of(input) {
        crate::maps::InputKind::Scenario => named("world"),
        crate::maps::InputKind::Ros => named("image").map(|p| crate::maps::ros::image_file(&p)),
        _ => None,
    };
    let other_bytes = match other {
        Some(p) => {
            use std::io::Read;
            let mut b = Vec::new();
            if let Ok(f) = std::fs::File::open(&p) {
                let _ = f.take(crate::input::MAX_INPUT_BYTES).read_to_end(&mut b);
            }
            b
        }
        None => Vec::new(),
    };
    Ok(sha256_hex(&[own.as_bytes(), &other_bytes]))
}

impl Provenance {
    /// The provenance of a batch of `inputs` run with `opts`.
    pub fn of(inputs: &[PathBuf], opts: &JobOptions) -> Result<Provenance> {
        let settings = settings_json(opts);
        let mut map = BTreeMap::new();
        for i in inputs {
            map.insert(i.to_string_lossy().into_owned(), input_sha256(i)?);
        }
        Ok(Provenance {
            antnav_version: env!("CARGO_PKG_VERSION").to_string(),
            settings_sha256: sha256_hex(&[settings.to_string().as_bytes()]),
            settings,
            inputs: map,
        })
    }

    /// The provenance of the same inputs run with other options (a sweep's combination):
    /// the inputs are not read again.
    pub fn with_options(&self, opts: &JobOptions) -> Provenance {
        let settings = settings_json(opts);
        Provenance {
            antnav_version: self.antnav_version.clone(),
            settings_sha256: sha256_hex(&[settings.to_string().as_bytes()]),
            settings,
            inputs: self.inputs.clone(),
        }
    }

    /// Stamp a record with what it was made from.
    pub fn stamp(&self, r: &mut RunRecord) {
        r.antnav_version = Some(self.antnav_version.clone());
        r.input_sha256 = self.inputs.get(&r.input).cloned();
        r.settings_sha256 = Some(self.settings_sha256.clone());
    }

    /// Why `r` was not made by this batch, or `None` when it was.
    pub fn mismatch(&self, r: &RunRecord) -> Option<&'static str> {
        if r.antnav_version.is_none() || r.settings_sha256.is_none() || r.input_sha256.is_none() {
            Some("made by an older antnav that did not record its settings")
        } else if r.antnav_version.as_deref() != Some(self.antnav_version.as_str()) {
            Some("made by another antnav version")
        } else if r.settings_sha256.as_deref() != Some(self.settings_sha256.as_str()) {
            Some("made with other settings")
        } else if r.input_sha256.as_deref() != self.inputs.get(&r.input).map(String::as_str) {
            Some("made from another content of the input file")
        } else {
            None
        }
    }
}

/// The settings that differ between two settings objects, as `key: old -> new` lines.
///
/// Values are compared at their own precision (issue #41): `old` comes from a settings file
/// an earlier antnav wrote, perhaps rounded to the digits it printed (7 or 12 significant
/// ones) or from a value held as an f32 (`0.8999999761581421` for 0.9), so a number that
/// agrees with the new one to the digits it was written with, or as the same f32, is no
/// difference. Numbers print in their shortest form (`0.9`, not `0.8999999761581421`).
pub fn settings_diff(old: &serde_json::Value, new: &serde_json::Value) -> Vec<String> {
    fn flatten<'v>(
        prefix: String,
        v: &'v serde_json::Value,
        out: &mut BTreeMap<String, &'v serde_json::Value>,
    ) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, v) in m {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flatten(key, v, out);
                }
            }
            other => {
                out.insert(prefix, other);
            }
        }
    }
    let (mut a, mut b) = (BTreeMap::new(), BTreeMap::new());
    flatten(String::new(), old, &mut a);
    flatten(String::new(), new, &mut b);
    let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    keys.into_iter()
        .filter(|k| match (a.get(*k), b.get(*k)) {
            (Some(x), Some(y)) => !same_setting(x, y),
            _ => true,
        })
        .map(|k| {
            let show = |m: &BTreeMap<String, &serde_json::Value>| {
                m.get(k).map_or("-".into(), |v| shortest(v))
            };
            format!("{k}: {} -> {}", show(&a), show(&b))
        })
        .collect()
}

/// Whether a setting read back (`old`) is the setting `new`, at `old`'s precision (see
/// [`settings_diff`]).
pub fn same_setting(old: &serde_json::Value, new: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (old, new) {
        (Value::Number(a), Value::Number(b)) => match (a.as_f64(), b.as_f64()) {
            (Some(x), Some(y)) => same_number(x, y) || a == b,
            _ => a == b,
        },
        (Value::Array(a), Value::Array(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same_setting(x, y))
        }
        (Value::Object(a), Value::Object(b)) => {
            a.len() == b.len()
                && a.iter()
                    .all(|(k, x)| b.get(k).is_some_and(|y| same_setting(x, y)))
        }
        (a, b) => a == b,
    }
}

/// The significant digits of `x`'s shortest decimal form.
fn significant_digits(x: f64) -> usize {
    let e = format!("{x:e}");
    let mantissa = e.split('e').next().unwrap_or("");
    mantissa.chars().filter(char::is_ascii_digit).count()
}

/// `x` to `digits` significant digits, as the nearest f64.
fn to_digits(x: f64, digits: usize) -> f64 {
    let d = digits.clamp(1, 17) - 1;
    format!("{x:.d$e}").parse().unwrap_or(x)
}

fn same_number(old: f64, new: f64) -> bool {
    if old == new {
        return true;
    }
    if !(old.is_finite() && new.is_finite()) {
        return false;
    }
    // Written rounded to the digits it was printed with (7 or 12 significant ones).
    let digits = significant_digits(old);
    if digits >= 7 && to_digits(new, digits) == old {
        return true;
    }
    // The same f32: one side an f32 widened to f64, the other its decimal.
    let f32_exact = |x: f64| (x as f32) as f64 == x;
    (f32_exact(old) || f32_exact(new)) && (old as f32) == (new as f32)
}

/// A value with its numbers in their shortest form: an f32 widened to f64 as the f32
/// (`0.9` for `0.8999999761581421`), else the shortest decimal that reads back as the f64.
pub fn shortest(v: &serde_json::Value) -> String {
    use serde_json::Value;
    match v {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            let wide = format!("{x:?}");
            if (x as f32) as f64 == x {
                let narrow = format!("{:?}", x as f32);
                if narrow.len() < wide.len() {
                    return narrow;
                }
            }
            wide
        }
        Value::Array(a) => format!(
            "[{}]",
            a.iter().map(shortest).collect::<Vec<_>>().join(", ")
        ),
        Value::Object(m) => format!(
            "{{{}}}",
            m.iter()
                .map(|(k, v)| format!("{k:?}: {}", shortest(v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        other => other.to_string(),
    }
}

/// Seeds `first..=last` of a batch: a range, never listed (issue #41: `--seeds 10000000`
/// was a vector of ten million seeds, and its settings file listed them all).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeedRange {
    /// The first seed.
    pub first: u64,
    /// The last seed, included.
    pub last: u64,
}

impl SeedRange {
    /// How many seeds (at least 1).
    pub fn len(&self) -> u64 {
        self.last - self.first + 1
    }

    /// Never: a range has at least one seed.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The `i`-th seed (0-based).
    pub fn get(&self, i: u64) -> u64 {
        self.first + i
    }

    /// Where `seed` is in the range.
    pub fn index_of(&self, seed: u64) -> Option<u64> {
        (self.first..=self.last)
            .contains(&seed)
            .then(|| seed - self.first)
    }

    /// The seeds, in order.
    pub fn iter(&self) -> std::ops::RangeInclusive<u64> {
        self.first..=self.last
    }

    /// As `--seeds` takes it: `A..=B`.
    pub fn spec(&self) -> String {
        format!("{}..={}", self.first, self.last)
    }
}

/// Parse `--seeds`, the same grammar in every command: `N` (seeds 1..N), or `A..B` and
/// `A..=B` (both ends included; `K..K` is the one seed K).
pub fn parse_seed_range(s: &str) -> std::result::Result<SeedRange, String> {
    let bad = || format!("expected N (seeds 1..N), A..B or A..=B (both ends included), got {s:?}");
    let (a, b) = if let Some((a, b)) = s.split_once("..") {
        let b = b.strip_prefix('=').unwrap_or(b);
        let a: u64 = a.trim().parse().map_err(|_| bad())?;
        let b: u64 = b.trim().parse().map_err(|_| bad())?;
        if b < a {
            return Err(format!("empty seed range {s:?}"));
        }
        (a, b)
    } else {
        let n: u64 = s.trim().parse().map_err(|_| bad())?;
        if n == 0 {
            return Err(format!(
                "{s:?}: N seeds means 1..N, so N must be at least 1"
            ));
        }
        (1, n)
    };
    if b - a >= MAX_SEEDS {
        return Err(format!(
            "{s:?}: {} seeds, over the limit of {MAX_SEEDS}",
            (b - a).saturating_add(1)
        ));
    }
    Ok(SeedRange { first: a, last: b })
}

/// [`parse_seed_range`] as the list of its seeds (checked before the list is made).
pub fn parse_seeds(s: &str) -> std::result::Result<Vec<u64>, String> {
    parse_seed_range(s).map(|r| r.iter().collect())
}

/// The most seeds one `--seeds` may name.
pub const MAX_SEEDS: u64 = 10_000_000;

/// Parse `K/N` (1 <= K <= N).
pub fn parse_shard(s: &str) -> std::result::Result<(usize, usize), String> {
    let bad = || format!("expected K/N with 1 <= K <= N, got {s:?}");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// `--shard`: a slice given as K/N, or `auto` from the scheduler's environment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardSpec {
    /// The K-th of N slices (1-based).
    Fixed(usize, usize),
    /// From the scheduler: see [`shard_from_env`].
    Auto,
}

/// `K/N` or `auto`.
pub fn parse_shard_spec(s: &str) -> std::result::Result<ShardSpec, String> {
    if s.trim() == "auto" {
        return Ok(ShardSpec::Auto);
    }
    parse_shard(s)
        .map(|(k, n)| ShardSpec::Fixed(k, n))
        .map_err(|e| format!("{e}, or auto"))
}

/// The shard (K, N) a scheduler's environment names, read through `var`: a Slurm job
/// array (`SLURM_ARRAY_TASK_ID` with `SLURM_ARRAY_TASK_MIN` and `_MAX` or `_COUNT`, and
/// `_STEP` if not 1; with `shards` = N from `--shards`, the task id itself is K, 1 to N, so
/// that a task submitted again alone keeps its slice), or a Kubernetes Indexed Job
/// (`JOB_COMPLETION_INDEX`, 0-based, with `--shards N`). `Err` says what is missing or
/// wrong.
pub fn shard_from_env(
    var: impl Fn(&str) -> Option<String>,
    shards: Option<usize>,
) -> std::result::Result<(usize, usize), String> {
    let num = |name: &str| -> std::result::Result<Option<i64>, String> {
        match var(name) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<i64>()
                .map(Some)
                .map_err(|_| format!("{name}={v:?} is not a whole number")),
        }
    };
    if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
        if let Some(n) = shards {
            // The task id is the shard's number: a task submitted again on its own
            // (`sbatch --array=K`, an array of one) keeps its slice of the N.
            if id < 1 || id as usize > n {
                return Err(format!(
                    "SLURM_ARRAY_TASK_ID={id}: with --shards {n} the array's task ids are the \
                     shard numbers 1 to {n}"
                ));
            }
            return Ok((id as usize, n));
        }
        let step = num("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let count = num("SLURM_ARRAY_TASK_COUNT")?;
        let (min, n) = match (
            num("SLURM_ARRAY_TASK_MIN")?,
            num("SLURM_ARRAY_TASK_MAX")?,
            count,
        ) {
            (Some(min), Some(max), _) => (min, (max - min) / step + 1),
            (Some(min), None, Some(c)) => (min, c),
            (None, _, Some(c)) => (0, c),
            _ => {
                return Err(
                    "SLURM_ARRAY_TASK_ID is set but not SLURM_ARRAY_TASK_MIN with _MAX or _COUNT"
                        .into(),
                );
            }
        };
        let k = (id - min) / step + 1;
        if n < 1 || k < 1 || k > n || (id - min) % step != 0 {
            return Err(format!(
                "SLURM_ARRAY_TASK_ID={id} is not one of the array's {n} tasks from {min} step {step}"
            ));
        }
        return Ok((k as usize, n as usize));
    }
    if let Some(idx) = num("JOB_COMPLETION_INDEX")? {
        let Some(n) = shards else {
            return Err(
                "JOB_COMPLETION_INDEX is set: give the job's completions as --shards N".into(),
            );
        };
        if idx < 0 || idx as usize >= n {
            return Err(format!(
                "JOB_COMPLETION_INDEX={idx} is not below --shards {n}"
            ));
        }
        return Ok((idx as usize + 1, n));
    }
    Err(
        "--shard auto: no scheduler environment (a Slurm array's SLURM_ARRAY_TASK_ID, or a \
         Kubernetes Indexed Job's JOB_COMPLETION_INDEX with --shards N); give --shard K/N"
            .into(),
    )
}

/// The (input, seed) pairs of a batch, in order, and the slice a shard takes.
pub fn pairs(
    inputs: &[PathBuf],
    seeds: &[u64],
    shard: Option<(usize, usize)>,
) -> Vec<(PathBuf, u64)> {
    let all = inputs
        .iter()
        .flat_map(|i| seeds.iter().map(move |&s| (i.clone(), s)));
    match shard {
        Some((k, n)) => all
            .enumerate()
            .filter(|(idx, _)| idx % n == k - 1)
            .map(|(_, p)| p)
            .collect(),
        None => all.collect(),
    }
}

/// A line of a results file that is not a run record.
#[derive(Debug, Clone, PartialEq)]
pub struct BadLine {
    /// 1-based line number.
    pub line: usize,
    /// 1-based column where it stops being a record.
    pub column: usize,
    /// Why it is not one.
    pub what: String,
}

/// A results file as read: its records, the lines in it that are not records, and whether
/// its last line was cut off (a run killed while its line was written: not done).
#[derive(Debug, Clone, Default)]
pub struct Records {
    /// The whole records, in file order.
    pub records: Vec<RunRecord>,
    /// Lines that are not run records, but the last one cut off.
    pub bad: Vec<BadLine>,
    /// The line number of a last line cut off mid-record, if there is one.
    pub torn_last: Option<usize>,
}

/// Read a JSONL results file (a missing file has no records). A line cut off at the end of
/// the file (an interrupted write) is `torn_last`; any other line that is not a record,
/// cut off or not, is in `bad` (issue #41: a corrupted middle line was dropped silently).
pub fn read_records_checked(path: &Path) -> Result<Records> {
    let f = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Records::default()),
        Err(source) => {
            return Err(Error::Io {
                path: path.to_path_buf(),
                source,
            });
        }
    };
    let mut out = Records::default();
    // A cut-off line is the torn last line only if no record follows it.
    let mut pending: Option<BadLine> = None;
    for (n, line) in std::io::BufReader::new(f).lines().enumerate() {
        let line = line.map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        if line.trim().is_empty() {
            continue;
        }
        out.bad.extend(pending.take());
        match serde_json::from_str::<RunRecord>(&line) {
            Ok(r) => out.records.push(r),
            Err(e) => {
                let bad = BadLine {
                    line: n + 1,
                    column: e.column(),
                    what: if e.is_eof() {
                        format!("a line cut off ({e})")
                    } else {
                        e.to_string()
                    },
                };
                if e.is_eof() {
                    pending = Some(bad);
                } else {
                    out.bad.push(bad);
                }
            }
        }
    }
    out.torn_last = pending.map(|b| b.line);
    Ok(out)
}

/// Read a JSONL results file: its records. A torn last line (an interrupted write) is
/// skipped; any other line that is not a record is an error naming the file and the line.
pub fn read_records(path: &Path) -> Result<Vec<RunRecord>> {
    let read = read_records_checked(path)?;
    if let Some(b) = read.bad.first() {
        return Err(Error::Input {
            file: Some(path.to_path_buf()),
            location: Some(crate::error::Location {
                line: b.line,
                column: b.column,
            }),
            what: format!("not a run record: {}", b.what),
        });
    }
    Ok(read.records)
}

/// Appends records to a JSONL file as runs finish, one whole line per write.
pub struct Appender {
    file: Mutex<std::fs::File>,
    path: PathBuf,
}

impl Appender {
    /// Open `path` for appending and lock it for this process (a second batch on the same
    /// file is refused, issue #12); a torn last line is cut off first.
    pub fn open(path: &Path) -> Result<Appender> {
        let io = |source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(Error::Input {
                    file: Some(path.to_path_buf()),
                    location: None,
                    what: "another antnav batch is writing to this file (it is locked): wait \
                           for it to end, or give another --out"
                        .into(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io(e)),
        }
        if let Ok(text) = std::fs::read(path)
            && !text.is_empty()
            && !text.ends_with(b"\n")
        {
            let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            file.set_len(keep as u64).map_err(io)?;
        }
        Ok(Appender {
            file: Mutex::new(file),
            path: path.to_path_buf(),
        })
    }

    /// Keep only `keep` in the file, after appending `set_aside` to `aside` (nothing is lost:
    /// the records set aside are written and synced before the file is cut).
    pub fn replace(&self, keep: &[RunRecord], set_aside: &[RunRecord], aside: &Path) -> Result<()> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| Error::Io { path, source }
        };
        let mut a = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(aside)
            .map_err(io(aside))?;
        a.write_all(record_lines(set_aside)?.as_bytes())
            .and_then(|()| a.sync_all())
            .map_err(io(aside))?;
        let kept = record_lines(keep)?;
        let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        f.set_len(0)
            .and_then(|()| f.write_all(kept.as_bytes()))
            .and_then(|()| f.sync_all())
            .map_err(io(&self.path))
    }

    /// Append one record as a whole line and flush it.
    pub fn append(&self, r: &RunRecord) -> Result<()> {
        let mut line = crate::output::report_json_line(r)
            .map_err(|e| Error::output(format!("cannot encode a run record: {e}")))?;
        line.push('\n');
        let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        f.write_all(line.as_bytes())
            .and_then(|_| f.flush())
            .map_err(|source| Error::Io {
                path: self.path.clone(),
                source,
            })
    }
}

/// The pairs of `todo` not yet in `done`.
pub fn remaining(todo: Vec<(PathBuf, u64)>, done: &[RunRecord]) -> Vec<(PathBuf, u64)> {
    let seen: HashSet<(String, u64)> = done.iter().map(|r| (r.input.clone(), r.seed)).collect();
    todo.into_iter()
        .filter(|(i, s)| !seen.contains(&(i.to_string_lossy().into_owned(), *s)))
        .collect()
}

/// The most runs one batch may have (sweep combinations x inputs x seeds), checked before
/// anything is made: a run's index is a `u64`, and no machine runs more.
pub const MAX_RUNS: u64 = 1 << 32;

/// One swept setting: its `section.key` and its values, in the order given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// `section.key`, e.g. `robot.radius`.
    pub key: String,
    /// The values, each once.
    pub values: Vec<serde_json::Value>,
}

/// A value as records keep it, for telling values apart: a number at the 12 significant
/// digits a record is written with ([`crate::output::report_json_line`]), so `1`, `1.0` and
/// the 1.0 read back from a record are one value; other values as JSON.
pub fn value_key(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.to_string(),
            (_, Some(u), _) => u.to_string(),
            (_, _, Some(x)) => {
                let r: f64 = format!("{x:.11e}").parse().unwrap_or(x);
                if r.fract() == 0.0 && r.abs() < 9e15 {
                    (r as i64).to_string()
                } else {
                    r.to_string()
                }
            }
            _ => n.to_string(),
        },
        serde_json::Value::Array(a) => {
            format!(
                "[{}]",
                a.iter().map(value_key).collect::<Vec<_>>().join(",")
            )
        }
        other => other.to_string(),
    }
}

/// One run of a [`Product`], decoded from its index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    /// Its index in the product.
    pub index: u64,
    /// Its combination of the sweeps' values ([`Product::params`]).
    pub combination: u64,
    /// Its input, an index into [`Product::inputs`].
    pub input: usize,
    /// Its seed.
    pub seed: u64,
}

/// The runs of a batch: every combination of the sweeps x every input x every seed, in
/// that order (the sweeps' first key varying slowest, the seed fastest). Run `i` is decoded
/// from `i` (mixed radix), never listed, so a batch of billions of runs, or a shard of it,
/// costs nothing until it runs (issue #41: 100,000 combinations took 44 s and 2.6 GB for a
/// shard of one run).
#[derive(Debug, Clone)]
pub struct Product {
    axes: Vec<Axis>,
    inputs: Vec<String>,
    seeds: SeedRange,
    combinations: u64,
    runs: u64,
    /// Per axis: [`value_key`] -> the value's position.
    lookup: Vec<std::collections::HashMap<String, usize>>,
}

impl PartialEq for Product {
    fn eq(&self, other: &Product) -> bool {
        self.description() == other.description()
    }
}

impl Product {
    /// The product of `axes` x `inputs` x `seeds`. `Err` when a key is swept twice, a value
    /// is given twice, an axis or the inputs are empty, or there are more than [`MAX_RUNS`]
    /// runs (checked before anything is allocated for them).
    pub fn new(
        axes: Vec<Axis>,
        inputs: Vec<String>,
        seeds: SeedRange,
    ) -> std::result::Result<Product, String> {
        if inputs.is_empty() {
            return Err("no inputs".into());
        }
        if seeds.last < seeds.first {
            return Err(format!("empty seed range {}..={}", seeds.first, seeds.last));
        }
        let mut lookup = Vec::with_capacity(axes.len());
        for (n, axis) in axes.iter().enumerate() {
            if axis.values.is_empty() {
                return Err(format!("{}: no values", axis.key));
            }
            if axes[..n].iter().any(|a| a.key == axis.key) {
                return Err(format!("{} is swept twice", axis.key));
            }
            let mut at = std::collections::HashMap::new();
            for (i, v) in axis.values.iter().enumerate() {
                if let Some(j) = at.insert(value_key(v), i) {
                    return Err(format!(
                        "{}: the value {} is given twice (as {} and {})",
                        axis.key, v, axis.values[j], v
                    ));
                }
            }
            lookup.push(at);
        }
        let too_many = |what: String| {
            format!("{what}: more than the limit of {MAX_RUNS} runs a batch may have")
        };
        let combinations = axes.iter().try_fold(1u64, |acc, a| {
            acc.checked_mul(a.values.len() as u64)
                .filter(|&c| c <= MAX_RUNS)
        });
        let Some(combinations) = combinations else {
            return Err(too_many(format!(
                "{} sweep combinations",
                axes.iter()
                    .map(|a| a.values.len().to_string())
                    .collect::<Vec<_>>()
                    .join(" x ")
            )));
        };
        let runs = combinations
            .checked_mul(inputs.len() as u64)
            .and_then(|r| r.checked_mul(seeds.len()))
            .filter(|&r| r <= MAX_RUNS);
        let Some(runs) = runs else {
            return Err(too_many(format!(
                "{combinations} combinations x {} inputs x {} seeds",
                inputs.len(),
                seeds.len()
            )));
        };
        Ok(Product {
            axes,
            inputs,
            seeds,
            combinations,
            runs,
            lookup,
        })
    }

    /// How many runs.
    pub fn len(&self) -> u64 {
        self.runs
    }

    /// Never: a product has at least one run.
    pub fn is_empty(&self) -> bool {
        self.runs == 0
    }

    /// How many combinations of the sweeps' values (1 without sweeps).
    pub fn combinations(&self) -> u64 {
        self.combinations
    }

    /// The swept settings.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The inputs, as named on the command line.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// The seeds.
    pub fn seeds(&self) -> SeedRange {
        self.seeds
    }

    /// Runs per combination: inputs x seeds.
    fn per_combination(&self) -> u64 {
        self.inputs.len() as u64 * self.seeds.len()
    }

    /// Run `i` (below [`Product::len`]).
    pub fn run(&self, i: u64) -> Run {
        let per = self.per_combination();
        let rest = i % per;
        Run {
            index: i,
            combination: i / per,
            input: (rest / self.seeds.len()) as usize,
            seed: self.seeds.get(rest % self.seeds.len()),
        }
    }

    /// The swept values of combination `c` (empty without sweeps).
    pub fn params(&self, mut c: u64) -> Params {
        let mut p = Params::new();
        for axis in self.axes.iter().rev() {
            let n = axis.values.len() as u64;
            p.insert(axis.key.clone(), axis.values[(c % n) as usize].clone());
            c /= n;
        }
        p
    }

    /// The combination whose swept values are `params`, if it is one of the product's.
    pub fn combination_of(&self, params: &Params) -> Option<u64> {
        if params.len() != self.axes.len() {
            return None;
        }
        let mut c = 0u64;
        for (axis, at) in self.axes.iter().zip(&self.lookup) {
            let i = *at.get(&value_key(params.get(&axis.key)?))?;
            c = c * axis.values.len() as u64 + i as u64;
        }
        Some(c)
    }

    /// The index of the run of `input`, `params` and `seed`, if it is one of the product's.
    pub fn index_of(&self, input: &str, params: &Params, seed: u64) -> Option<u64> {
        let c = self.combination_of(params)?;
        let i = self.inputs.iter().position(|x| x == input)? as u64;
        let s = self.seeds.index_of(seed)?;
        Some((c * self.inputs.len() as u64 + i) * self.seeds.len() + s)
    }

    /// The index of the run a record is of, if it is one of the product's.
    pub fn index_of_record(&self, r: &RunRecord) -> Option<u64> {
        self.index_of(&r.input, &r.params, r.seed)
    }

    /// A run as a person reads it: `worlds/a.toml seed 3 [planner.ants=5]`.
    pub fn label(&self, i: u64) -> String {
        let r = self.run(i);
        let params = params_label(&self.params(r.combination));
        format!(
            "{} seed {}{}",
            self.inputs[r.input],
            r.seed,
            if params.is_empty() {
                String::new()
            } else {
                format!(" [{params}]")
            }
        )
    }

    /// What the product is, for a settings file: the inputs, the seeds as a range, the
    /// sweeps' keys and values, and the number of runs (not one entry per run).
    pub fn description(&self) -> serde_json::Value {
        serde_json::json!({
            "inputs": self.inputs,
            "seeds": self.seeds,
            "sweep": self.axes,
            "runs": self.runs,
        })
    }

    /// The product a [`Product::description`] describes.
    pub fn from_description(v: &serde_json::Value) -> std::result::Result<Product, String> {
        let inputs: Vec<String> =
            serde_json::from_value(v["inputs"].clone()).map_err(|e| format!("inputs: {e}"))?;
        let seeds: SeedRange =
            serde_json::from_value(v["seeds"].clone()).map_err(|e| format!("seeds: {e}"))?;
        let axes: Vec<Axis> = match &v["sweep"] {
            serde_json::Value::Null => Vec::new(),
            s => serde_json::from_value(s.clone()).map_err(|e| format!("sweep: {e}"))?,
        };
        Product::new(axes, inputs, seeds)
    }
}

/// How many of `total` runs the K-th of N shards has (all without a shard).
pub fn shard_len(total: u64, shard: Option<(usize, usize)>) -> u64 {
    match shard {
        None => total,
        Some((k, n)) => {
            let (k, n) = (k as u64, n as u64);
            if total < k { 0 } else { (total - k) / n + 1 }
        }
    }
}

/// The `j`-th run index of a shard: the K-th of N takes runs K-1, K-1+N, K-1+2N, ...
pub fn shard_index(shard: Option<(usize, usize)>, j: u64) -> u64 {
    match shard {
        None => j,
        Some((k, n)) => k as u64 - 1 + j * n as u64,
    }
}

/// Whether run `i` is in the shard.
pub fn in_shard(shard: Option<(usize, usize)>, i: u64) -> bool {
    shard.is_none_or(|(k, n)| i % n as u64 == k as u64 - 1)
}

impl Product {
    /// The combinations a shard has runs of, in order: one step per combination, not per
    /// run.
    pub fn shard_combinations(
        &self,
        shard: Option<(usize, usize)>,
    ) -> impl Iterator<Item = u64> + '_ {
        let per = self.per_combination();
        let (k, n) = shard.map_or((1, 1), |(k, n)| (k as u64, n as u64));
        let mut next = k - 1;
        std::iter::from_fn(move || {
            if next >= self.runs {
                return None;
            }
            let c = next / per;
            // The shard's first run of a later combination.
            let start = (c + 1) * per;
            let r = start % n;
            let want = k - 1;
            next = start + (want + n - r) % n;
            Some(c)
        })
    }
}

/// A run's identity in a swept batch: input, params, seed.
pub fn run_key(r: &RunRecord) -> (String, String, u64) {
    (r.input.clone(), params_label(&r.params), r.seed)
}

/// Per-input statistics.
#[derive(Debug, Clone, Serialize)]
pub struct InputSummary {
    /// The input as named on the command line.
    pub input: String,
    /// The swept settings of this row (`batch --sweep`); absent without sweeps.
    #[serde(skip_serializing_if = "Params::is_empty")]
    pub params: Params,
    /// Runs recorded for it, one per seed, errors included.
    pub runs: usize,
    /// Runs that could not be done (their `error` is set).
    pub errors: usize,
    /// Share of runs that reached the goal.
    pub success_rate: f64,
    /// Runs with at least one collision, and collisions in all.
    pub runs_with_collisions: usize,
    /// Collisions over all its runs.
    pub collisions: usize,
    /// Mean length of the first plans found, world units; null when none was.
    pub length_mean: Option<f64>,
    /// Median of those lengths (nearest rank), world units.
    pub length_p50: Option<f64>,
    /// 95th percentile of those lengths (nearest rank), world units.
    pub length_p95: Option<f64>,
    /// Median of the runs' planning time ([`RunRecord::plan_ms`]), errors left out, ms.
    pub plan_ms_p50: Option<f64>,
    /// 95th percentile of the same (nearest rank), ms.
    pub plan_ms_p95: Option<f64>,
    /// Replans over all its runs.
    pub replans: usize,
    /// Replans per run.
    pub replans_mean: f64,
}

/// Nearest-rank percentile of sorted values.
fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil().max(1.0) as usize;
    Some(sorted[rank.min(sorted.len()) - 1])
}

/// Summaries per (input, params), inputs in name order; records are deduplicated by
/// (input, params, seed).
pub fn summarise(records: &[RunRecord]) -> Vec<InputSummary> {
    type Runs<'r> = (Params, BTreeMap<u64, &'r RunRecord>);
    let mut by: BTreeMap<(&str, String), Runs> = BTreeMap::new();
    for r in records {
        by.entry((&r.input, params_label(&r.params)))
            .or_insert_with(|| (r.params.clone(), BTreeMap::new()))
            .1
            .entry(r.seed)
            .or_insert(r);
    }
    by.into_iter()
        .map(|((input, _), (params, runs))| {
            let rs: Vec<&RunRecord> = runs.into_values().collect();
            let n = rs.len();
            let mut lengths: Vec<f64> = rs.iter().filter_map(|r| r.length).collect();
            lengths.sort_by(f64::total_cmp);
            let mut ms: Vec<f64> = rs
                .iter()
                .filter(|r| r.error.is_none())
                .map(|r| r.plan_ms)
                .collect();
            ms.sort_by(f64::total_cmp);
            let replans: usize = rs.iter().map(|r| r.replans).sum();
            InputSummary {
                input: input.to_string(),
                params,
                runs: n,
                errors: rs.iter().filter(|r| r.error.is_some()).count(),
                success_rate: rs.iter().filter(|r| r.reached_goal).count() as f64 / n.max(1) as f64,
                runs_with_collisions: rs.iter().filter(|r| r.collisions > 0).count(),
                collisions: rs.iter().map(|r| r.collisions).sum(),
                length_mean: (!lengths.is_empty())
                    .then(|| lengths.iter().sum::<f64>() / lengths.len() as f64),
                length_p50: percentile(&lengths, 50.0),
                length_p95: percentile(&lengths, 95.0),
                plan_ms_p50: percentile(&ms, 50.0),
                plan_ms_p95: percentile(&ms, 95.0),
                replans,
                replans_mean: replans as f64 / n.max(1) as f64,
            }
        })
        .collect()
}

/// The summary as a Markdown table.
pub fn summary_table(s: &[InputSummary]) -> String {
    let f = |x: Option<f64>, d: usize| x.map_or("-".to_string(), |v| format!("{v:.d$}"));
    let mut out = String::from(
        "| input | runs | success | collisions (runs) | length mean | p50 | p95 | plan ms p50 | p95 | replans | errors |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in s {
        let input = if r.params.is_empty() {
            r.input.clone()
        } else {
            format!("{} [{}]", r.input, params_label(&r.params))
        };
        out.push_str(&format!(
            "| {} | {} | {:.1} % | {} ({}) | {} | {} | {} | {} | {} | {} | {} |\n",
            input,
            r.runs,
            100.0 * r.success_rate,
            r.collisions,
            r.runs_with_collisions,
            f(r.length_mean, 2),
            f(r.length_p50, 2),
            f(r.length_p95, 2),
            f(r.plan_ms_p50, 1),
            f(r.plan_ms_p95, 1),
            r.replans,
            r.errors
        ));
    }
    out
}

/// Records as JSON lines, as results files have them.
pub(crate) fn record_lines(records: &[RunRecord]) -> Result<String> {
    let mut out = String::new();
    for r in records {
        out.push_str(
            &crate::output::report_json_line(r)
                .map_err(|e| Error::output(format!("cannot encode a run record: {e}")))?,
        );
        out.push('\n');
    }
    Ok(out)
}

/// Write `records` to `path` as a results file, whole or not at all.
pub fn write_records(path: &Path, records: &[RunRecord]) -> Result<()> {
    crate::output::write_atomic(path, record_lines(records)?.as_bytes())
}

#[cfg(test)]
mod shard_tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            vars.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn the_shard_comes_from_slurm_or_kubernetes() {
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "4"),
        ];
        assert_eq!(shard_from_env(env(&slurm), None), Ok((3, 4)));
        let zero = [
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "10"),
        ];
        assert_eq!(shard_from_env(env(&zero), None), Ok((1, 10)));
        let stepped = [
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "9"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ];
        assert_eq!(shard_from_env(env(&stepped), None), Ok((3, 5)));
        // With --shards the task id is the shard: task 3 resubmitted alone is still 3 of 4.
        let alone = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "3"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
        ];
        assert_eq!(shard_from_env(env(&alone), None), Ok((1, 1)));
        assert_eq!(shard_from_env(env(&alone), Some(4)), Ok((3, 4)));
        assert!(shard_from_env(env(&alone), Some(2)).is_err());
        let k8s = [("JOB_COMPLETION_INDEX", "2")];
        assert_eq!(shard_from_env(env(&k8s), Some(4)), Ok((3, 4)));
        assert!(
            shard_from_env(env(&k8s), None)
                .unwrap_err()
                .contains("--shards")
        );
        assert!(shard_from_env(env(&k8s), Some(2)).is_err());
        let err = shard_from_env(env(&[]), None).unwrap_err();
        assert!(err.contains("no scheduler environment"), "{err}");
        let bad = [("SLURM_ARRAY_TASK_ID", "x")];
        assert!(
            shard_from_env(env(&bad), None)
                .unwrap_err()
                .contains("not a whole number")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_and_shards_parse() {
        assert_eq!(parse_seeds("1..3").unwrap(), vec![1, 2, 3]);
        assert_eq!(parse_seeds("5..=6").unwrap(), vec![5, 6]);
        // N alone: seeds 1..N, as in every command; one seed K is K..K.
        assert_eq!(parse_seeds("3").unwrap(), vec![1, 2, 3]);
        assert_eq!(parse_seeds("7..7").unwrap(), vec![7]);
        assert!(parse_seeds("0").is_err());
        assert!(
            parse_seeds("1..100000000000").is_err(),
            "over the limit, before allocating"
        );
        assert!(parse_seeds("3..1").is_err());
        assert!(parse_seeds("a..b").is_err());
        assert_eq!(parse_shard("2/4").unwrap(), (2, 4));
        assert!(parse_shard("0/4").is_err());
        assert!(parse_shard("5/4").is_err());
    }

    #[test]
    fn shards_partition_the_pairs() {
        let inputs = vec![PathBuf::from("a"), PathBuf::from("b")];
        let seeds: Vec<u64> = (1..=7).collect();
        let all = pairs(&inputs, &seeds, None);
        let mut union: Vec<_> = (1..=3)
            .flat_map(|k| pairs(&inputs, &seeds, Some((k, 3))))
            .collect();
        union.sort();
        let mut sorted = all.clone();
        sorted.sort();
        assert_eq!(union, sorted);
        assert_eq!(all.len(), 14);
    }

    fn product(sizes: &[usize], inputs: usize, seeds: (u64, u64)) -> Product {
        let axes = sizes
            .iter()
            .enumerate()
            .map(|(a, &n)| Axis {
                key: format!("planner.k{a}"),
                values: (0..n).map(|v| serde_json::json!(v * 10 + a)).collect(),
            })
            .collect();
        let inputs = (0..inputs).map(|i| format!("in{i}")).collect();
        let seeds = SeedRange {
            first: seeds.0,
            last: seeds.1,
        };
        Product::new(axes, inputs, seeds).unwrap()
    }

    #[test]
    fn a_product_decodes_each_run_from_its_index_in_the_listed_order() {
        let p = product(&[3, 2], 2, (5, 8));
        assert_eq!(p.len(), 3 * 2 * 2 * 4);
        // As the runs were once listed: combinations (the first key slowest), inputs, seeds.
        let mut i = 0;
        for a in 0..3 {
            for b in 0..2 {
                for input in 0..2 {
                    for seed in 5..=8 {
                        let run = p.run(i);
                        assert_eq!((run.input, run.seed), (input, seed));
                        let params = p.params(run.combination);
                        assert_eq!(params["planner.k0"], serde_json::json!(a * 10));
                        assert_eq!(params["planner.k1"], serde_json::json!(b * 10 + 1));
                        assert_eq!(p.index_of(&format!("in{input}"), &params, seed), Some(i));
                        i += 1;
                    }
                }
            }
        }
        assert_eq!(i, p.len());
        let params = p.params(0);
        assert_eq!(
            p.index_of("in0", &params, 9),
            None,
            "a seed outside the range"
        );
        assert_eq!(p.index_of("other", &params, 5), None);
        let mut other = params.clone();
        other.insert("planner.k1".into(), serde_json::json!(99));
        assert_eq!(p.index_of("in0", &other, 5), None, "a value not swept");
        // A value read back from a record (a float of the integer) is the same value.
        let mut read = params.clone();
        read.insert("planner.k0".into(), serde_json::json!(0.0));
        assert_eq!(p.index_of("in0", &read, 5), Some(0));
    }

    #[test]
    fn a_shard_visits_its_combinations_once_each_without_listing_its_runs() {
        for (sizes, inputs, seeds) in [
            (vec![3usize, 2], 2usize, (1u64, 4u64)),
            (vec![7], 1, (1, 1)),
            (vec![], 3, (1, 5)),
        ] {
            let p = product(&sizes, inputs, seeds);
            for n in 1..=30usize {
                for k in 1..=n {
                    let shard = Some((k, n));
                    let idx: Vec<u64> = (0..shard_len(p.len(), shard))
                        .map(|j| shard_index(shard, j))
                        .collect();
                    let brute: Vec<u64> = (0..p.len()).filter(|&i| in_shard(shard, i)).collect();
                    assert_eq!(idx, brute, "{k}/{n}");
                    let mut combos: Vec<u64> =
                        brute.iter().map(|&i| p.run(i).combination).collect();
                    combos.dedup();
                    assert_eq!(
                        p.shard_combinations(shard).collect::<Vec<_>>(),
                        combos,
                        "{k}/{n}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_product_is_bounded_and_its_axes_distinct() {
        let big = Axis {
            key: "planner.ants".into(),
            values: (1..=1000).map(|v| serde_json::json!(v)).collect(),
        };
        let seeds = SeedRange {
            first: 1,
            last: 10_000_000,
        };
        let err = Product::new(vec![big.clone()], vec!["a".into()], seeds).unwrap_err();
        assert!(err.contains("limit of 4294967296"), "{err}");
        let ten_million = Product::new(vec![], vec!["a".into()], seeds).unwrap();
        assert_eq!(ten_million.len(), 10_000_000);
        let twice = Product::new(vec![big.clone(), big], vec!["a".into()], seeds);
        assert!(twice.unwrap_err().contains("swept twice"));
        let dup = Axis {
            key: "robot.radius".into(),
            values: vec![serde_json::json!(1), serde_json::json!(1.0)],
        };
        let err = Product::new(vec![dup], vec!["a".into()], seeds).unwrap_err();
        assert!(err.contains("given twice"), "{err}");
        // The description reads back as the same product.
        let p = product(&[3, 2], 2, (5, 8));
        assert_eq!(Product::from_description(&p.description()).unwrap(), p);
    }

    #[test]
    fn settings_compare_at_their_own_precision() {
        let old = serde_json::json!({
            "planner": {"rho": 0.8999999761581421, "ants": 10},
            "sim": {"dt": 0.01666667},
            "jitter": 0.0,
            "start": [1.0, 2.0],
        });
        let new = serde_json::json!({
            "planner": {"rho": 0.9, "ants": 10},
            "sim": {"dt": 1.0 / 60.0},
            "jitter": 0.0,
            "start": [1.0, 2.0],
        });
        assert_eq!(settings_diff(&old, &new), Vec::<String>::new());
        // 12 significant digits, as reports round.
        let rounded = serde_json::json!({"sim": {"dt": 0.0166666666667}});
        let exact = serde_json::json!({"sim": {"dt": 1.0 / 60.0}});
        assert!(settings_diff(&rounded, &exact).is_empty());
        // Real differences, in the shortest form.
        let other = serde_json::json!({
            "planner": {"rho": 0.8, "ants": 12},
            "sim": {"dt": 0.02},
            "jitter": 5.0,
            "start": [1.0, 2.5],
        });
        assert_eq!(
            settings_diff(&old, &other),
            vec![
                "jitter: 0.0 -> 5.0",
                "planner.ants: 10 -> 12",
                "planner.rho: 0.9 -> 0.8",
                "sim.dt: 0.01666667 -> 0.02",
                "start: [1.0, 2.0] -> [1.0, 2.5]",
            ]
        );
        // A small value is no rounding of a larger one.
        let a = serde_json::json!({"x": 0.5});
        let b = serde_json::json!({"x": 0.54});
        assert_eq!(settings_diff(&a, &b), vec!["x: 0.5 -> 0.54"]);
    }

    #[test]
    fn a_corrupted_middle_line_is_reported_and_a_torn_last_line_is_not_done() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.jsonl");
        let rec = |seed| {
            let mut r = run_one(Path::new("no/such.toml"), seed, &JobOptions::default());
            r.seed = seed;
            serde_json::to_string(&r).unwrap()
        };
        let (a, b, c) = (rec(1), rec(2), rec(3));
        std::fs::write(&p, format!("{a}\n{}\n{c}\n{}", &b[..10], &c[..10])).unwrap();
        let read = read_records_checked(&p).unwrap();
        assert_eq!(read.records.len(), 2);
        assert_eq!(read.bad.len(), 1);
        assert_eq!(read.bad[0].line, 2);
        assert_eq!(read.torn_last, Some(4));
        let err = read_records(&p).unwrap_err().to_string();
        assert!(
            err.contains("r.jsonl:2:") && err.contains("not a run record"),
            "{err}"
        );
    }

    #[test]
    fn percentiles_are_nearest_rank() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), Some(10.0));
        assert_eq!(percentile(&v, 95.0), Some(19.0));
        assert_eq!(percentile(&[], 50.0), None);
    }
}
