//! `antnav batch` and `antnav merge`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use super::plan::PlanFlags;
use antnav::batch::{self, Appender, RunRecord};
use antnav::error::{Error, Result};
use antnav::job::JobOptions;
use antnav::output::write_atomic;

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
    /// points as `X,Y;X,Y`). Repeatable: the batch runs every combination x input x seed,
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

pub fn run(args: &BatchArgs) -> Result<()> {
    run_inner(args)
}

pub fn merge(args: &MergeArgs) -> Result<()> {
    merge_inner(args)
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

/// The job options of a batch's flags, checked.
fn base_options(args: &BatchArgs) -> Result<JobOptions> {
    if args.flags.seed.is_some() {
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
    args.drive.options(&args.flags)
}

/// A setting swept, as `--sweep` gave it.
struct Sweep {
    key: String,
    values: Vec<serde_json::Value>,
}

fn parse_sweep(text: &str) -> Result<Sweep> {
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
    let sep = if matches!(name, "start" | "goal") {
        ';'
    } else {
        ','
    };
    let values: Vec<serde_json::Value> = vals
        .split(sep)
        .map(str::trim)
        .filter(|v| !v.is_empty())
        .map(|v| {
            // A value that is no number (a NaN included), boolean or point stays a string,
            // for the key's check to refuse where a string does not belong.
            let finite = |x: &str| x.trim().parse::<f64>().ok().filter(|f| f.is_finite());
            if let Ok(i) = v.parse::<i64>() {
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
            }
        })
        .collect();
    for v in &values {
        super::config::check(name, &super::config::Raw::from_json(v))
            .map_err(|e| bad(format!("{key}: {e}")))?;
    }
    if values.is_empty() {
        return Err(bad("no values".into()));
    }
    Ok(Sweep {
        key: key.to_string(),
        values,
    })
}

/// Every combination of the sweeps, with its job options: the batch's own flags with each
/// swept value given as its flag.
fn combinations(args: &BatchArgs) -> Result<Vec<(batch::Params, JobOptions)>> {
    if args.sweep.is_empty() {
        return Ok(vec![(batch::Params::new(), base_options(args)?)]);
    }
    let sweeps = args
        .sweep
        .iter()
        .map(|s| parse_sweep(s))
        .collect::<Result<Vec<_>>>()?;
    // The command line without its sweeps; a swept flag must not be given as well.
    let argv = super::ARGS.get().cloned().unwrap_or_default();
    let mut base: Vec<std::ffi::OsString> = Vec::new();
    let mut skip = false;
    for a in argv {
        if skip {
            skip = false;
            continue;
        }
        let text = a.to_string_lossy();
        if text == "--sweep" {
            skip = true;
            continue;
        }
        if text.starts_with("--sweep=") {
            continue;
        }
        base.push(a);
    }
    for sw in &sweeps {
        let long = format!(
            "--{}",
            sw.key.split('.').nth(1).unwrap_or("").replace('_', "-")
        );
        if base.iter().any(|a| {
            let t = a.to_string_lossy();
            t == long.as_str() || t.starts_with(&format!("{long}="))
        }) {
            return Err(Error::input(format!(
                "--sweep {}: {long} is given as well; give one or the other",
                sw.key
            )));
        }
    }
    let mut combos: Vec<batch::Params> = vec![batch::Params::new()];
    for sw in &sweeps {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                sw.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.insert(sw.key.clone(), v.clone());
                    c
                })
            })
            .collect();
    }
    if combos.len() > 100_000 {
        return Err(Error::input(format!(
            "--sweep: {} combinations; at most 100000",
            combos.len()
        )));
    }
    combos
        .into_iter()
        .map(|params| {
            let mut argv = base.clone();
            for (key, value) in &params {
                let name = key.split('.').nth(1).unwrap_or("");
                let flags =
                    super::config::flags_for(name, value, &|l| super::takes_flag("batch", l))
                        .map_err(|e| Error::input(format!("--sweep {key}: {e}")))?;
                argv.extend(flags);
            }
            let cli = super::parse(&argv).map_err(|e| {
                Error::input(format!(
                    "--sweep {}: {}",
                    batch::params_label(&params),
                    e.render().to_string().lines().next().unwrap_or("").trim()
                ))
            })?;
            let super::Command::Batch(a) = cli.command else {
                return Err(Error::input("--sweep: only batch sweeps"));
            };
            Ok((params, base_options(&a)?))
        })
        .collect()
}

fn run_inner(args: &BatchArgs) -> Result<()> {
    let seeds = &args.seeds.0;
    let combos = combinations(args)?;
    let shard = match args.shard {
        None => None,
        Some(batch::ShardSpec::Fixed(k, n)) => Some((k, n)),
        Some(batch::ShardSpec::Auto) => Some(
            batch::shard_from_env(|k| std::env::var(k).ok(), args.shards).map_err(Error::input)?,
        ),
    };
    if let (Some((k, n)), Some(batch::ShardSpec::Auto)) = (shard, args.shard) {
        errln!("antnav batch: shard {k}/{n} from the scheduler's environment");
    }
    let todo = batch::runs_of(&args.inputs, seeds, combos.len(), shard);
    let provenances = combos
        .iter()
        .map(|(_, opts)| batch::Provenance::of(&args.inputs, opts))
        .collect::<Result<Vec<_>>>()?;
    let provenance = &provenances[0];
    // Which combination a record belongs to, and what differs if it is stale.
    let combo_of = |r: &RunRecord| combos.iter().position(|(p, _)| *p == r.params);
    let mismatch = |r: &RunRecord| -> Option<&'static str> {
        match combo_of(r) {
            Some(c) => provenances[c].mismatch(r),
            None => Some("of other --sweep values"),
        }
    };
    // Locked before anything is read: a second batch on the same file is refused.
    let appender = Appender::open(&args.out)?;
    let sidecar = side_file(&args.out, "settings.json");
    let (done, stale): (Vec<RunRecord>, Vec<RunRecord>) = batch::read_records(&args.out)?
        .into_iter()
        .partition(|r| mismatch(r).is_none());
    if !stale.is_empty() {
        // Say what differs: the settings file of the earlier batch against these settings.
        let mut why: Vec<String> = stale
            .iter()
            .filter_map(&mismatch)
            .map(str::to_string)
            .collect();
        why.sort();
        why.dedup();
        let old = std::fs::read_to_string(&sidecar)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        let mut diff = Vec::new();
        if let Some(old) = &old {
            diff = batch::settings_diff(&old["settings"], &provenance.settings);
            if let Some(v) = old["antnav_version"].as_str()
                && v != provenance.antnav_version
            {
                diff.push(format!(
                    "antnav version: {v} -> {}",
                    provenance.antnav_version
                ));
            }
            for (input, sha) in &provenance.inputs {
                if let Some(was) = old["inputs"][input].as_str()
                    && was != sha
                {
                    diff.push(format!("{input}: its content changed"));
                }
            }
        }
        let aside = side_file(&args.out, "stale.jsonl");
        errln!(
            "antnav batch: {} runs in {} were {}{}; they are moved to {} and run again",
            stale.len(),
            args.out.display(),
            why.join(", "),
            if diff.is_empty() {
                String::new()
            } else {
                format!(" ({})", diff.join("; "))
            },
            aside.display()
        );
        appender.replace(&done, &stale, &aside)?;
    }
    let mut side = provenance.to_json();
    // What the whole batch is, so that merge can check its parts belong together and say
    // which runs are missing.
    side["batch"] = serde_json::json!({
        "inputs": args.inputs.iter().map(|i| i.to_string_lossy()).collect::<Vec<_>>(),
        "seeds": seeds,
        "sweep": args.sweep,
        "runs": seeds.len() * args.inputs.len() * combos.len(),
        "shard": shard.map(|(k, n)| format!("{k}/{n}")),
    });
    if combos.len() > 1 {
        side["sweep"] = serde_json::json!(args.sweep);
        side["combinations"] = serde_json::Value::Array(
            combos
                .iter()
                .zip(&provenances)
                .map(|((params, _), p)| serde_json::json!({"params": params, "settings_sha256": p.settings_sha256, "settings": p.settings}))
                .collect(),
        );
    }
    write_atomic(
        &sidecar,
        antnav::output::report_json(&side)
            .map_err(|e| Error::output(format!("cannot encode the settings: {e}")))?
            .as_bytes(),
    )?;
    let done_keys: std::collections::HashSet<(String, String, u64)> =
        done.iter().map(batch::run_key).collect();
    let key_of = |(input, seed, c): &(std::path::PathBuf, u64, usize)| {
        (
            input.to_string_lossy().into_owned(),
            batch::params_label(&combos[*c].0),
            *seed,
        )
    };
    let left: Vec<(std::path::PathBuf, u64, usize)> = todo
        .iter()
        .filter(|t| !done_keys.contains(&key_of(t)))
        .cloned()
        .collect();
    if left.len() < todo.len() {
        errln!(
            "antnav batch: {} of {} runs already in {}, running the other {}",
            todo.len() - left.len(),
            todo.len(),
            args.out.display(),
            left.len()
        );
    }
    let replay = replay_flags(&batch_argv());
    let bar = ProgressBar::new(left.len() as u64);
    if std::io::stderr().is_terminal() {
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
    } else {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    // Ctrl-C: the progress bar cleared, and how to go on. Every finished run is already a
    // whole line in --out (a torn last line is dropped on resuming).
    {
        let (bar, out, total) = (bar.clone(), args.out.clone(), left.len());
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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .map_err(|e| Error::input(format!("--jobs: {e}")))?;
    let results: Vec<Result<RunRecord>> = pool.install(|| {
        left.par_iter()
            .map(|(input, seed, c)| {
                let mut r = batch::run_one(input, *seed, &combos[*c].1);
                r.params = combos[*c].0.clone();
                r.replay = Some(replay_command(&replay, &r));
                provenances[*c].stamp(&mut r);
                appender.append(&r)?;
                bar.inc(1);
                Ok(r)
            })
            .collect()
    });
    bar.finish_and_clear();
    let mut records = done;
    for r in results {
        records.push(r?);
    }
    let wanted: std::collections::HashSet<(String, String, u64)> =
        todo.iter().map(key_of).collect();
    records.retain(|r| wanted.contains(&batch::run_key(r)));
    finish(&records, args.summary.as_ref(), args.html.as_ref())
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
        out.push(tok);
        out.extend(value);
    }
    out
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
    let tag = format!("{stem}-seed{}", r.seed);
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

/// `results.jsonl` -> `results.jsonl.<suffix>`, beside it.
fn side_file(out: &std::path::Path, suffix: &str) -> std::path::PathBuf {
    let mut name = out.as_os_str().to_owned();
    name.push(".");
    name.push(suffix);
    std::path::PathBuf::from(name)
}

fn merge_inner(args: &MergeArgs) -> Result<()> {
    let mut records = Vec::new();
    let mut seen = std::collections::HashSet::new();
    // What each record's provenance was first seen as, and in which file: parts of
    // different batches do not merge.
    let mut first: std::collections::HashMap<String, (String, std::path::PathBuf)> =
        std::collections::HashMap::new();
    let mut check = |what: String, value: String, file: &std::path::Path| -> Result<()> {
        match first.get(&what) {
            Some((v, f)) if *v != value => Err(Error::input(format!(
                "{} and {} are parts of different batches: their {what} differ ({v} against \
                 {value}); merge the parts of one batch",
                f.display(),
                file.display()
            ))),
            Some(_) => Ok(()),
            None => {
                first.insert(what, (value, file.to_path_buf()));
                Ok(())
            }
        }
    };
    let mut expected: Option<(serde_json::Value, std::path::PathBuf)> = None;
    for f in &args.files {
        // A part that is missing is an error here (a batch's own --out may not exist yet,
        // which `read_records` allows for resuming).
        if let Err(source) = std::fs::metadata(f) {
            return Err(Error::Io {
                path: f.clone(),
                source,
            });
        }
        // The batch the part says it belongs to (written beside it by `batch`).
        let side = std::fs::read_to_string(side_file(f, "settings.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        if let Some(side) = &side {
            let mut b = side["batch"].clone();
            if let Some(o) = b.as_object_mut() {
                o.remove("shard");
            }
            check("batch (inputs, seeds, sweeps)".into(), b.to_string(), f)?;
            check("settings".into(), side["settings_sha256"].to_string(), f)?;
            if expected.is_none() && b.is_object() {
                expected = Some((side.clone(), f.clone()));
            }
        }
        for r in batch::read_records(f)? {
            if let Some(v) = &r.antnav_version {
                check("antnav versions".into(), v.clone(), f)?;
            }
            if let Some(sha) = &r.input_sha256 {
                check(format!("contents of {}", r.input), sha.clone(), f)?;
            }
            if let Some(sha) = &r.settings_sha256 {
                check(
                    format!("settings ({})", batch::params_label(&r.params)),
                    sha.clone(),
                    f,
                )?;
            }
            if seen.insert(batch::run_key(&r)) {
                records.push(r);
            }
        }
    }
    if let Some((side, from)) = &expected {
        let inputs: Vec<String> = side["batch"]["inputs"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|v| v.as_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default();
        let seeds: Vec<u64> = side["batch"]["seeds"]
            .as_array()
            .map(|a| a.iter().filter_map(|v| v.as_u64()).collect())
            .unwrap_or_default();
        let combos: Vec<batch::Params> = match side["combinations"].as_array() {
            Some(c) => c
                .iter()
                .filter_map(|c| serde_json::from_value(c["params"].clone()).ok())
                .collect(),
            None => vec![batch::Params::new()],
        };
        let mut missing = Vec::new();
        for params in &combos {
            for input in &inputs {
                for &seed in &seeds {
                    if !seen.contains(&(input.clone(), batch::params_label(params), seed)) {
                        missing.push(format!(
                            "{input} seed {seed}{}",
                            if params.is_empty() {
                                String::new()
                            } else {
                                format!(" [{}]", batch::params_label(params))
                            }
                        ));
                    }
                }
            }
        }
        if !missing.is_empty() {
            let list = missing
                .iter()
                .take(10)
                .cloned()
                .collect::<Vec<_>>()
                .join("; ");
            let more = if missing.len() > 10 {
                format!(" and {} more", missing.len() - 10)
            } else {
                String::new()
            };
            let what = format!(
                "{} of the batch's {} runs (as {} describes it) are in none of the parts: \
                 {list}{more}",
                missing.len(),
                inputs.len() * seeds.len() * combos.len(),
                side_file(from, "settings.json").display()
            );
            if !args.allow_missing {
                return Err(Error::input(format!(
                    "{what}; run the missing shards, or --allow-missing to summarise the rest"
                )));
            }
            errln!("antnav merge: warning: {what}");
        }
    }
    records.sort_by_key(batch::run_key);
    if let Some(out) = &args.out {
        let mut text = String::new();
        for r in &records {
            text.push_str(
                &antnav::output::report_json_line(r)
                    .map_err(|e| Error::output(format!("cannot encode a run record: {e}")))?,
            );
            text.push('\n');
        }
        write_atomic(out, text.as_bytes())?;
    }
    finish(&records, args.summary.as_ref(), args.html.as_ref())
}
