//! `antnav batch` and `antnav merge`.

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use super::plan::PlanFlags;
use antnav::error::{Error, Result};
use antnav::output::write_atomic;
use antnav::runs::batch::{self, RunRecord};
use antnav::runs::job::JobOptions;
use antnav::runs::resume;
use antnav::settings::Settings;

#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  antnav batch worlds/paper.toml worlds/scenarios/paper_blocked.toml --seeds 1..100 --out results.jsonl\n  antnav batch worlds/clutter.toml --seeds 1..500 --jitter 2.0 --jobs 2 --out jitter.jsonl --summary jitter.json --html jitter.html\n  antnav batch worlds/*.toml --seeds 1..1000 --shard 3/10 --out part-3.jsonl\n  antnav merge part-*.jsonl --out all.jsonl\n\nRunning again with the same --out skips the pairs already in the file.\n\nExit codes: 0 the batch ran (runs that failed are records, not an exit code), 2 bad input, 130 interrupted (Ctrl-C; run the same command again to resume)."
)]
pub struct BatchArgs {
    /// World or scenario files.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub flags: PlanFlags,
    #[command(flatten)]
    pub drive: super::simulate::DriveFlags,
    /// Seeds: N (1..N), A..B or A..=B (both ends included; K..K for the one seed K).
    #[arg(long, value_parser = super::parse_seed_list, help_heading = "Runs")]
    pub seeds: super::SeedList,
    /// Parallel runs [default: the number of cores].
    #[arg(long, help_heading = "Runs")]
    pub jobs: Option<usize>,
    /// Run only the K-th of N slices of the (input, seed) pairs.
    /// Run only the K-th of N slices of the runs; `auto`: K and N from the scheduler's
    /// environment (a Slurm job array's SLURM_ARRAY_TASK_ID/_MIN/_MAX or _COUNT, or a
    /// Kubernetes Indexed Job's JOB_COMPLETION_INDEX with --shards N).
    #[arg(long, value_name = "K/N|auto", value_parser = batch::parse_shard_spec, help_heading = "Runs")]
    pub shard: Option<batch::ShardSpec>,
    /// The number of shards, for --shard auto: a Kubernetes Indexed Job's completions; with
    /// a Slurm array of tasks 1-N, N, and the task id is then the shard (a task submitted
    /// again alone with `sbatch --array=K` keeps its slice).
    #[arg(long, value_name = "N", help_heading = "Runs")]
    pub shards: Option<usize>,
    /// Sweep a setting: `section.key=V1,V2,...` with the config file's keys
    /// (`robot.radius=0.2,0.3`, `planner.ants=5,10,20`, `controller.lookahead=0.5,1.0`;
    /// points as `X,Y;X,Y`, footprints as `[[X,Y],...];[[X,Y],...]`). Repeatable, each key once and each value once (and not also
    /// as its flag or in --config): the batch runs every combination x input x seed,
    /// each record carries its values in `params`, the summary has a row per (input,
    /// params), and --shard and resume work over the whole product.
    #[arg(long, value_name = "KEY=V1,V2,...", help_heading = "Runs")]
    pub sweep: Vec<String>,
    /// Results, one JSON line per run, appended as runs finish.
    #[arg(long, help_heading = "Output")]
    pub out: PathBuf,
    /// Also write the summary as JSON.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub summary: Option<PathBuf>,
    /// Also write a self-contained HTML report: per input success, collisions and
    /// histograms, and every run in a sortable table, the worst first.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub html: Option<PathBuf>,
}

#[derive(Args, Debug)]
#[command(
    after_help = "Example:\n  antnav merge part-1.jsonl part-2.jsonl --out all.jsonl --summary all.json\n\nExit codes: 0 merged, 2 bad input (a missing part, parts of different batches, runs in no part)."
)]
pub struct MergeArgs {
    /// JSONL result files (from batch runs or shards).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Summarise even when runs of the batch are in none of the parts (they are listed).
    #[arg(long, help_heading = "Input")]
    pub allow_missing: bool,
    /// Write the joined results here (one line per (input, seed)).
    #[arg(long, help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Also write the summary as JSON.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub summary: Option<PathBuf>,
    /// Also write a self-contained HTML report: per input success, collisions and
    /// histograms, and every run in a sortable table, the worst first.
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub html: Option<PathBuf>,
}

fn finish(records: &[RunRecord], summary: Option<&PathBuf>, html: Option<&PathBuf>) -> Result<()> {
    let s = batch::summarise(records);
    outln!("{}", batch::summary_table(&s));
    print_worst(records);
    if let Some(p) = summary {
        let json = antnav::output::report_json(&s)
            .map_err(|e| Error::output(format!("cannot encode the summary: {e}")))?;
        write_atomic(p, json.as_bytes())?;
    }
    if let Some(p) = html {
        let title = format!(
            "antnav batch: {} runs over {} inputs",
            records.len(),
            s.len()
        );
        let page = antnav::render::replay::batch_page(&title, records, &s)?;
        write_atomic(p, page.as_bytes())?;
        errln!(
            "antnav: wrote {} ({} KB)",
            p.display(),
            page.len().div_ceil(1024)
        );
    }
    Ok(())
}

/// The checks of a batch's own flags, once: `--seed`, `--jobs`, the inputs.
fn check_runs(args: &BatchArgs) -> Result<()> {
    if args.flags.settings().planner.seed.is_some() {
        return Err(Error::input(
            "--seed: a batch runs every seed of --seeds (N, A..B, or K..K for one seed); give --seeds",
        ));
    }
    if args.jobs == Some(0) {
        return Err(Error::input("--jobs: must be at least 1"));
    }
    for i in &args.inputs {
        if !i.is_file() {
            return Err(Error::Io {
                path: i.clone(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            });
        }
    }
    Ok(())
}

/// A setting swept, as `--sweep` gave it: its key and values, each value once.
fn parse_sweep(text: &str) -> Result<batch::Axis> {
    let bad = |why: String| Error::input(format!("--sweep {text}: {why}"));
    let (key, vals) = text
        .split_once('=')
        .ok_or_else(|| bad("expected SECTION.KEY=V1,V2,...".into()))?;
    let (section, name) = key
        .split_once('.')
        .ok_or_else(|| bad("the key is section.key, e.g. robot.radius".into()))?;
    if !super::config::known(section, name) {
        return Err(bad(format!(
            "unknown key {key}; the keys are the config file's ([planner], [robot], [controller], [sim])"
        )));
    }
    let long = name.replace('_', "-");
    if !super::takes_flag("batch", &long) {
        return Err(bad(format!("batch has no flag --{long} to sweep")));
    }
    // Values that hold commas themselves (points, footprints) are split at semicolons.
    let sep = if matches!(name, "start" | "goal" | "footprint") {
        ';'
    } else {
        ','
    };
    let mut values: Vec<serde_json::Value> = Vec::new();
    // Each value once: `planner.ants=5,5` ran everything twice (issue #41).
    let mut seen: std::collections::HashMap<String, &str> = std::collections::HashMap::new();
    // A value that is no number (a NaN included), boolean or point stays a string, for the
    // key's check to refuse where a string does not belong.
    let finite = |x: &str| x.trim().parse::<f64>().ok().filter(|f| f.is_finite());
    for v in vals.split(sep).map(str::trim).filter(|v| !v.is_empty()) {
        let value = if let Ok(i) = v.parse::<i64>() {
            serde_json::json!(i)
        } else if let Some(f) = finite(v) {
            serde_json::json!(f)
        } else if v == "true" || v == "false" {
            serde_json::json!(v == "true")
        } else if let Some(p) = (sep == ';')
            .then(|| v.split(',').map(finite).collect::<Option<Vec<f64>>>())
            .flatten()
        {
            serde_json::json!(p)
        } else {
            serde_json::json!(v)
        };
        super::config::check(name, &super::config::Raw::from_json(&value))
            .map_err(|e| bad(format!("{key}: {e}")))?;
        if let Some(first) = seen.insert(batch::value_key(&value), v) {
            return Err(bad(if first == v {
                format!("{key}: the value {v} is given twice; give each value once")
            } else {
                format!(
                    "{key}: the values {first} and {v} are the same value; give each value once"
                )
            }));
        }
        values.push(value);
    }
    if values.is_empty() {
        return Err(bad("no values".into()));
    }
    Ok(batch::Axis {
        key: key.to_string(),
        values,
    })
}

/// Whether `settings` give `section.key`.
fn gives(settings: &Settings, key: &str) -> bool {
    let (section, name) = key.split_once('.').unwrap_or((key, ""));
    serde_json::to_value(settings)
        .ok()
        .and_then(|v| v.get(section).and_then(|s| s.get(name)).cloned())
        .is_some_and(|v| !v.is_null())
}

/// The sweeps of a batch, checked: each key once, each value once, no key given as its flag
/// as well (on the command line or in the `--config` file).
fn sweeps(args: &BatchArgs) -> Result<Vec<batch::Axis>> {
    let mut axes: Vec<batch::Axis> = Vec::new();
    for (n, text) in args.sweep.iter().enumerate() {
        let axis = parse_sweep(text)?;
        if let Some(prev) = axes.iter().position(|a| a.key == axis.key) {
            // `--sweep k=5 --sweep k=6` silently kept 6 (issue #41).
            return Err(Error::input(format!(
                "--sweep {}: the key is given twice (--sweep {} and --sweep {}); give all its \
                 values in one --sweep",
                axis.key, args.sweep[prev], args.sweep[n]
            )));
        }
        axes.push(axis);
    }
    let flags = args.flags.layer().overlay(&args.drive.layer());
    for axis in &axes {
        let long = format!(
            "--{}",
            axis.key.split('.').nth(1).unwrap_or("").replace('_', "-")
        );
        let cell_flag = match axis.key.as_str() {
            "planner.start" => args.flags.start_cell.is_some().then_some("--start-cell"),
            "planner.goal" => args.flags.goal_cell.is_some().then_some("--goal-cell"),
            _ => None,
        };
        let why = if let Some(cell) = cell_flag {
            format!("{cell} is given as well")
        } else if gives(&flags, &axis.key) {
            format!("{long} is given as well")
        } else if gives(&args.flags.file, &axis.key) {
            let file = super::config_path().unwrap_or_default();
            format!("the config file {file} sets {} as well", axis.key)
        } else {
            continue;
        };
        return Err(Error::input(format!(
            "--sweep {}: {why}; give one or the other",
            axis.key
        )));
    }
    Ok(axes)
}

/// The job options of one combination of a batch's sweeps: the batch's settings with each
/// swept value set (no command line parsed again), and the start and goal cells the flags
/// give (`--start-cell`), which no sweep sets.
fn options_of(base: &Settings, params: &batch::Params, cells: Cells) -> Result<JobOptions> {
    let label = batch::params_label(params);
    let mut settings = base.clone();
    for (key, value) in params {
        settings
            .set(key, value)
            .map_err(|e| Error::input(format!("--sweep {e}")))?;
    }
    let mut opts = settings
        .job_options()
        .map_err(|e| Error::input(format!("--sweep {label}: {e}")))?;
    let cell =
        |c: Option<(u32, u32)>| c.map(|(col, row)| antnav::maps::Endpoint::Cell { col, row });
    opts.start = cell(cells.0).or(opts.start);
    opts.goal = cell(cells.1).or(opts.goal);
    Ok(opts)
}

/// `--start-cell` and `--goal-cell`.
type Cells = (Option<(u32, u32)>, Option<(u32, u32)>);

/// One combination of a batch's sweeps, made when a run needs it.
struct Combo {
    params: batch::Params,
    opts: JobOptions,
    provenance: Arc<batch::Provenance>,
}

/// How many combinations [`Combos`] keeps made (a shard's runs come a combination at a
/// time, so a few suffice; the product may have billions).
const COMBOS_KEPT: usize = 256;

/// The combinations of a batch's sweeps, each made from its index when it is needed, a few
/// kept: never all of them (issue #41).
struct Combos {
    product: batch::Product,
    /// The batch's settings (the file's, then the flags), which a combination's values are
    /// set in.
    base: Settings,
    /// `--start-cell` and `--goal-cell`.
    cells: Cells,
    /// The provenance of the first combination: the inputs' hashes, read once.
    first: Arc<Combo>,
    kept: Mutex<HashMap<u64, Arc<Combo>>>,
}

impl Combos {
    fn new(args: &BatchArgs) -> Result<Combos> {
        check_runs(args)?;
        let axes = sweeps(args)?;
        let base = args.flags.settings().overlay(&args.drive.layer());
        let cells = (args.flags.start_cell, args.flags.goal_cell);
        let inputs = args
            .inputs
            .iter()
            .map(|i| i.to_string_lossy().into_owned())
            .collect();
        // Its size checked before anything is made for its runs.
        let product = batch::Product::new(axes, inputs, args.seeds.0)
            .map_err(|e| Error::input(format!("batch: {e} (--sweep values x inputs x --seeds)")))?;
        let params = product.params(0);
        let opts = if product.axes().is_empty() {
            args.drive.options(&args.flags)?
        } else {
            options_of(&base, &params, cells)?
        };
        let provenance = Arc::new(batch::Provenance::of(&args.inputs, &opts)?);
        Ok(Combos {
            product,
            base,
            cells,
            first: Arc::new(Combo {
                params,
                opts,
                provenance,
            }),
            kept: Mutex::new(HashMap::new()),
        })
    }

    /// Combination `c`: its swept values, job options and provenance.
    fn get(&self, c: u64) -> Result<Arc<Combo>> {
        if c == 0 {
            return Ok(self.first.clone());
        }
        let kept = |m: &Mutex<HashMap<u64, Arc<Combo>>>| {
            m.lock().unwrap_or_else(|p| p.into_inner()).get(&c).cloned()
        };
        if let Some(k) = kept(&self.kept) {
            return Ok(k);
        }
        let params = self.product.params(c);
        let opts = options_of(&self.base, &params, self.cells)?;
        let combo = Arc::new(Combo {
            provenance: Arc::new(self.first.provenance.with_options(&opts)),
            params,
            opts,
        });
        let mut m = self.kept.lock().unwrap_or_else(|p| p.into_inner());
        if m.len() >= COMBOS_KEPT {
            m.clear();
        }
        m.insert(c, combo.clone());
        Ok(combo)
    }

    /// Every combination the shard has runs of made once, in parallel, before any run: a
    /// combination its flags refuse (`--random-ants` above a swept `--ants`) is refused
    /// here, not halfway through. A chunk at a time: never a list of them all.
    fn check(&self, shard: Option<(usize, usize)>) -> Result<()> {
        if self.product.axes().is_empty() {
            return Ok(());
        }
        let mut it = self.product.shard_combinations(shard).peekable();
        while it.peek().is_some() {
            let chunk: Vec<u64> = it.by_ref().take(1024).collect();
            if let Some(e) = chunk.par_iter().find_map_first(|&c| self.get(c).err()) {
                return Err(e);
            }
        }
        Ok(())
    }
}

/// Resume asks for each combination's provenance by its index.
impl resume::Combinations for Combos {
    fn provenance(&self, c: u64) -> Result<Arc<batch::Provenance>> {
        self.get(c).map(|k| k.provenance.clone())
    }
}

/// `antnav batch`: the runs of the batch (or of its shard) not yet in `--out`, each appended
/// as it finishes, then the summary.
pub fn run(args: &BatchArgs) -> Result<()> {
    let combos = Combos::new(args)?;
    let product = &combos.product;
    let shard = shard_of(args)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .map_err(|e| Error::input(format!("--jobs: {e}")))?;
    pool.install(|| combos.check(shard))?;
    let provenance = &combos.first.provenance;
    let resume = pool.install(|| resume::Resume::open(&args.out, product, &combos))?;
    if !resume.stale.is_empty() {
        // Said before the records move: what was found, and where they go.
        let diff = resume.differences(provenance);
        errln!(
            "antnav batch: {} runs in {} were {}{}; they are moved to {} and run again",
            resume.stale.len(),
            args.out.display(),
            resume.why.join(", "),
            if diff.is_empty() {
                String::new()
            } else {
                format!(" ({})", diff.join("; "))
            },
            resume.aside_path().display()
        );
        resume.set_aside()?;
    }
    // What the whole batch is, so that merge can check its parts belong together and say
    // which runs are missing.
    resume::Manifest::new(provenance, product, shard).write(&resume::manifest_path(&args.out))?;
    let pending = resume.pending(product, shard);
    if pending.already > 0 {
        errln!(
            "antnav batch: {} of {} runs already in {}, running the other {}",
            pending.already,
            pending.todo,
            args.out.display(),
            pending.left()
        );
    }
    let replay = replay_flags(&batch_argv());
    let bar = progress_bar(pending.left());
    on_interrupt(&bar, &args.out, pending.left());
    // The shard's runs that are left, each decoded from its index as it is run.
    let results: Vec<Result<RunRecord>> = pool.install(|| {
        pending
            .runs()
            .map(|i| {
                let run = product.run(i);
                let combo = combos.get(run.combination)?;
                let mut r = batch::run_one(&args.inputs[run.input], run.seed, &combo.opts);
                r.params = combo.params.clone();
                r.replay = Some(replay_command(&replay, &r));
                combo.provenance.stamp(&mut r);
                resume.appender.append(&r)?;
                bar.inc(1);
                Ok(r)
            })
            .collect()
    });
    bar.finish_and_clear();
    // The shard's records: those done before and the new ones.
    let mut records = resume.into_shard_records(product, shard);
    for r in results {
        records.push(r?);
    }
    finish(&records, args.summary.as_ref(), args.html.as_ref())
}

/// The shard `--shard` gives: K/N as given, or from the scheduler's environment (said).
fn shard_of(args: &BatchArgs) -> Result<Option<(usize, usize)>> {
    match args.shard {
        None => Ok(None),
        Some(batch::ShardSpec::Fixed(k, n)) => Ok(Some((k, n))),
        Some(batch::ShardSpec::Auto) => {
            let (k, n) = batch::shard_from_env(|k| std::env::var(k).ok(), args.shards)
                .map_err(Error::input)?;
            errln!("antnav batch: shard {k}/{n} from the scheduler's environment");
            Ok(Some((k, n)))
        }
    }
}

/// A progress bar of `len` runs on a terminal; hidden otherwise (a log is no place for it).
fn progress_bar(len: u64) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if std::io::stderr().is_terminal() {
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar
}

/// Ctrl-C: the progress bar cleared, and how to go on (exit 130). Every finished run is
/// already a whole line in `out` (a torn last line is dropped on resuming).
fn on_interrupt(bar: &ProgressBar, out: &std::path::Path, total: u64) {
    let (bar, out) = (bar.clone(), out.to_path_buf());
    let _ = ctrlc::set_handler(move || {
        let done = bar.position();
        bar.finish_and_clear();
        errln!(
            "antnav batch: interrupted after {done} of {total} runs; they are in {}. Run \
             the same command again to resume: the runs already there are skipped.",
            out.display()
        );
        std::process::exit(130);
    });
}

/// A word as a POSIX shell reads it back: as is when it is plain, else single-quoted.
fn shell_word(w: &str) -> String {
    let plain = !w.is_empty()
        && w.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./,=:+@%".contains(c));
    if plain {
        w.to_string()
    } else {
        format!("'{}'", w.replace('\'', "'\\''"))
    }
}

/// The batch's own flags that `simulate` takes too (every one but those that choose the runs
/// and their outputs), as they were given (`argv` after the
/// `batch` subcommand): every setting a run depends on besides its input, seed and sweeps.
fn replay_flags(argv: &[std::ffi::OsString]) -> Vec<String> {
    use clap::CommandFactory;
    let cmd = super::Cli::command();
    let batch = cmd.find_subcommand("batch");
    let takes_value = |long: &str| {
        batch
            .and_then(|b| b.get_arguments().find(|a| a.get_long() == Some(long)))
            .or_else(|| cmd.get_arguments().find(|a| a.get_long() == Some(long)))
            .is_some_and(|a| a.get_action().takes_values())
    };
    let mut out = Vec::new();
    let mut it = argv.iter().map(|a| a.to_string_lossy().into_owned());
    while let Some(tok) = it.next() {
        if tok == "--" {
            break;
        }
        let Some(flag) = tok.strip_prefix("--") else {
            // An input: the replay names its own.
            continue;
        };
        let (name, inline) = match flag.split_once('=') {
            Some((n, _)) => (n.to_string(), true),
            None => (flag.to_string(), false),
        };
        let value = if takes_value(&name) && !inline {
            it.next()
        } else {
            None
        };
        // What chooses the runs and their outputs (`--seeds`, `--out`, `--sweep`, ...) is
        // what simulate does not take; global flags (`--config`) it takes.
        let global = cmd
            .get_arguments()
            .any(|a| a.get_long() == Some(name.as_str()));
        if !global && !super::takes_flag("simulate", &name) {
            continue;
        }
        // The batch's own outputs: a replay carrying `--html r.html` rewrote the batch's
        // report with its single run (issue #39). The replay writes files of its own.
        if BATCH_OUTPUTS.contains(&name.as_str()) {
            continue;
        }
        out.push(tok);
        out.extend(value);
    }
    out
}

/// The batch's flags that name its outputs (simulate takes `--html` too).
const BATCH_OUTPUTS: [&str; 3] = ["out", "summary", "html"];

/// The name a replay's files take: the input's stem and the seed, then the swept values
/// (`paper-seed3-ants10-radius0.2`), or their hash where they do not make a short, plain
/// file name (footprints, points): two combinations never share a picture.
fn replay_tag(stem: &str, r: &RunRecord) -> String {
    let mut tag = format!("{stem}-seed{}", r.seed);
    if r.params.is_empty() {
        return tag;
    }
    let slug: String = r
        .params
        .iter()
        .map(|(k, v)| {
            let name = k.split('.').nth(1).unwrap_or(k);
            let v = v.as_str().map_or_else(|| v.to_string(), str::to_string);
            format!("-{}{v}", name.replace('_', "-"))
        })
        .collect();
    if slug.len() <= 48
        && slug
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '.' | '_'))
    {
        tag.push_str(&slug);
    } else {
        use sha2::Digest;
        let json = serde_json::to_string(&r.params).unwrap_or_default();
        let hash = sha2::Sha256::digest(json.as_bytes());
        tag.push('-');
        tag.extend(hash.iter().take(4).map(|b| format!("{b:02x}")));
    }
    tag
}

/// The command that replays one run alone: `antnav simulate` on its input with the batch's
/// flags (`flags`, from [`replay_flags`]), its swept values and its seed, writing a picture
/// and the trajectory beside the working folder.
fn replay_command(flags: &[String], r: &RunRecord) -> String {
    let stem = std::path::Path::new(&r.input)
        .file_stem()
        .map_or("run".into(), |s| s.to_string_lossy().into_owned());
    let mut words: Vec<String> = vec!["antnav".into(), "simulate".into(), r.input.clone()];
    words.extend(flags.iter().cloned());
    for (key, value) in &r.params {
        let name = key.split('.').nth(1).unwrap_or("");
        if let Ok(f) = super::config::flags_for(name, value, &|l| super::takes_flag("simulate", l))
        {
            words.extend(f.into_iter().map(|w| w.to_string_lossy().into_owned()));
        }
    }
    let tag = replay_tag(&stem, r);
    words.extend([
        "--seed".into(),
        r.seed.to_string(),
        "--png".into(),
        format!("{tag}.png"),
        "--trajectory".into(),
        format!("{tag}.csv"),
    ]);
    words
        .iter()
        .map(|w| shell_word(w))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The batch's arguments after its subcommand, as the shell gave them (`--config FILE`
/// kept as a flag, not expanded).
fn batch_argv() -> Vec<std::ffi::OsString> {
    let all: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let at = all
        .iter()
        .position(|a| a == "batch")
        .map_or(all.len(), |i| i + 1);
    all[at..].to_vec()
}

/// How many of the worst runs the text summary lists with their replay commands.
const WORST_LISTED: usize = 3;

/// The runs that went wrong, worst first (errors, then most collisions, then not reaching
/// the goal, then the least clearance), each with the command that replays it.
fn print_worst(records: &[RunRecord]) {
    let mut bad: Vec<&RunRecord> = records
        .iter()
        .filter(|r| r.error.is_some() || r.collisions > 0 || !r.reached_goal)
        .collect();
    if bad.is_empty() {
        return;
    }
    bad.sort_by(|a, b| {
        (b.error.is_some(), b.collisions, !b.reached_goal)
            .cmp(&(a.error.is_some(), a.collisions, !a.reached_goal))
            .then(
                a.min_clearance
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.min_clearance.unwrap_or(f64::INFINITY)),
            )
            .then((&a.input, a.seed).cmp(&(&b.input, b.seed)))
    });
    outln!(
        "\n{} of {} runs went wrong; the worst, each replayed alone by its command:",
        bad.len(),
        records.len()
    );
    for r in bad.iter().take(WORST_LISTED) {
        let what = match &r.error {
            Some(e) => format!("error: {e}"),
            None => format!(
                "{}, {} collision{}",
                r.end_reason,
                r.collisions,
                if r.collisions == 1 { "" } else { "s" }
            ),
        };
        let params = batch::params_label(&r.params);
        let params = if params.is_empty() {
            String::new()
        } else {
            format!(" ({params})")
        };
        outln!("  {} seed {}{params}: {what}", r.input, r.seed);
        if let Some(cmd) = &r.replay {
            outln!("    {cmd}");
        }
    }
}

/// `antnav merge`: the parts of a batch joined (each run once, checked against the batch
/// their manifests describe), what was left out and why, then the summary.
pub fn merge(args: &MergeArgs) -> Result<()> {
    let m = resume::merge(&args.files, &parse_sweep)?;
    warn_unread(&m);
    if let Some(b) = &m.batch {
        warn_outside(&m, b);
        if b.missing > 0 {
            let what = missing_text(b);
            if !args.allow_missing {
                return Err(Error::input(format!(
                    "{what}; run the missing shards, or --allow-missing to summarise the rest"
                )));
            }
            errln!("antnav merge: warning: {what}");
        }
    }
    errln!(
        "antnav merge: {} runs from {} records in {} files{}",
        m.records.len(),
        m.read,
        args.files.len(),
        left_out(&m)
    );
    if let Some(out) = &args.out {
        batch::write_records(out, &m.records)?;
    }
    finish(&m.records, args.summary.as_ref(), args.html.as_ref())
}

/// The lines of the parts that are not records, and their last lines cut off.
fn warn_unread(m: &resume::Merged) {
    for (file, b) in &m.bad {
        errln!(
            "antnav merge: warning: {}:{}:{}: not a run record ({}); the line is left out",
            file.display(),
            b.line,
            b.column,
            b.what
        );
    }
    for (file, line) in &m.torn {
        errln!(
            "antnav merge: note: {}:{line}: the last line is cut off (a run killed while it \
             was written): that run is not done",
            file.display()
        );
    }
}

/// ` and N more` when `named` of `count` were named.
fn and_more(count: u64, named: usize) -> String {
    if count > named as u64 {
        format!(" and {} more", count - named as u64)
    } else {
        String::new()
    }
}

/// The records of runs outside the batch, left out.
fn warn_outside(m: &resume::Merged, b: &resume::MergedBatch) {
    if m.outside == 0 {
        return;
    }
    errln!(
        "antnav merge: warning: {} records are of runs outside the batch (as {} describes it: \
         {} runs), left out: {}{}",
        m.outside,
        b.manifest.display(),
        b.runs,
        m.outside_named.join("; "),
        and_more(m.outside as u64, m.outside_named.len())
    );
}

/// The runs of the batch that are in none of the parts, as a sentence.
fn missing_text(b: &resume::MergedBatch) -> String {
    format!(
        "{} of the batch's {} runs (as {} describes it) are in none of the parts: {}{}",
        b.missing,
        b.runs,
        b.manifest.display(),
        b.missing_named.join("; "),
        and_more(b.missing, b.missing_named.len())
    )
}

/// `; left out: ...`: which records were left out and why (empty when none were).
fn left_out(m: &resume::Merged) -> String {
    let mut ignored = Vec::new();
    if m.outside > 0 {
        ignored.push(format!("{} outside the batch", m.outside));
    }
    if m.twice > 0 {
        ignored.push(format!("{} of a run already in", m.twice));
    }
    if !m.bad.is_empty() {
        ignored.push(format!(
            "{} lines that are not records ({})",
            m.bad.len(),
            m.bad
                .iter()
                .take(5)
                .map(|(file, b)| format!("{}:{}", file.display(), b.line))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if !m.torn.is_empty() {
        ignored.push(format!("{} last lines cut off", m.torn.len()));
    }
    if ignored.is_empty() {
        String::new()
    } else {
        format!("; left out: {}", ignored.join(", "))
    }
}
