//! The `antnav` CLI (clap). Each subcommand parses its flags, calls the library and prints.
//!
//! Exit codes (a contract): 0 success, 2 bad input, 3 no path, 4 collision (simulate),
//! 5 goal not reached (simulate), 6 a path leaves the world or does not connect start and goal
//! (validate), 7 a path breaks a limit asked for (validate), 8 the planner refused the problem
//! (over a limit, e.g. `--algo optimal` on more than 1,000,000 corners: not a no-path claim).

/// `println!` for the CLI's results: a closed pipe (`antnav bench ... | head`) ends the
/// output quietly, and any other write error (a full disk, `> /dev/full`) is reported once
/// at the end with exit code 2, instead of the panic `println!` gives.
macro_rules! outln {
    ($($t:tt)*) => {
        $crate::cli::stdout_line(format_args!($($t)*))
    };
}

/// `eprintln!` for the CLI's messages, with control characters escaped as `outln!` does.
macro_rules! errln {
    ($($t:tt)*) => {
        $crate::cli::stderr_line(format_args!($($t)*))
    };
}

mod batch;
mod bench;
pub mod config;
mod paper;
mod plan;
mod simulate;
mod validate;

use std::io::Write;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};

/// Set once stdout cannot take more: later lines are dropped.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);
/// The first write error that was not a closed pipe.
static STDOUT_ERROR: OnceLock<String> = OnceLock::new();

/// Names and file names come from the user's files: a control character (an ANSI escape
/// sequence) or a bidirectional override in them would act on the terminal instead of being
/// read. Each becomes `\uXXXX`, which also keeps a JSON document valid (serde_json escapes
/// control characters itself, so only the overrides can occur there).
pub fn escape_controls(s: &str) -> std::borrow::Cow<'_, str> {
    let bad = |c: char| {
        (c.is_control() && c != '\n' && c != '\t')
            || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
    };
    if !s.chars().any(bad) {
        return s.into();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if bad(c) {
            out.push_str(&format!("\\u{:04x}", c as u32));
        } else {
            out.push(c);
        }
    }
    out.into()
}

/// Write one line to stderr (see `errln!`).
pub(crate) fn stderr_line(args: std::fmt::Arguments) {
    let text = args.to_string();
    let mut err = std::io::stderr().lock();
    let _ = err
        .write_all(escape_controls(&text).as_bytes())
        .and_then(|()| err.write_all(b"\n"));
}

/// Write one line to stdout (see `outln!`).
pub(crate) fn stdout_line(args: std::fmt::Arguments) {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let text = args.to_string();
    let mut out = std::io::stdout().lock();
    let written = out
        .write_all(escape_controls(&text).as_bytes())
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush());
    if let Err(e) = written {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            let _ = STDOUT_ERROR.set(e.to_string());
        }
    }
}

/// Every exit code the README documents, in one place.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// A path found (and driven to the goal, or valid).
    Ok = 0,
    /// Bad input (a file, a flag), or a file or output that could not be read or written.
    Input = 2,
    /// No path: proven or undecided, as the JSON's `no_path_proven` says.
    NoPath = 3,
    /// The robot touched an obstacle (simulate), or the path does (validate).
    Collision = 4,
    /// The run ended short of the goal (time up, stuck, or the given path ended short).
    NotReached = 5,
    /// validate: the path leaves the world or does not join start and goal.
    Disconnected = 6,
    /// validate: a limit asked for (turn, segment length, repeated points) is broken.
    Infeasible = 7,
    /// The planner refused the problem (over a limit): no claim about a path either way.
    Refused = 8,
}

impl Exit {
    /// The process exit code.
    pub fn code(self) -> i32 {
        self as i32
    }
}

#[derive(Parser)]
#[command(
    name = "antnav",
    version,
    about = "Headless mobile-robot planning with a hybrid ant colony (HACO)",
    long_about = "antnav reads a world of static obstacles, turns them into rapier2d colliders, \
rasterises a safety-inflated grid and plans a collision-free path with the hybrid ant colony \
algorithm (HACO) of \"Global path planning approach based on ant colony optimization algorithm\".",
    after_help = "Examples:\n  antnav simulate worlds/paper.toml\n  antnav plan worlds/paper.toml\n  antnav plan worlds/paper.toml --json > plan.json && antnav validate worlds/paper.toml plan.json\n  antnav plan worlds/paper.toml --preset paper --json\n  antnav plan worlds/u_trap.toml --moves all8 --seed 7"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Settings from a TOML (or YAML) file with sections [planner], [robot], [controller]
    /// and [sim], keys as the flags without dashes (`ants = 20`, `cruise_speed = 0.5`);
    /// flags on the command line override it. Examples in configs/. A Nav2 params YAML gives
    /// the robot: its global_costmap's (else local_costmap's) footprint, footprint_padding
    /// and robot_radius; its other keys are ignored.
    #[arg(long, global = true, value_name = "FILE", help_heading = "Input")]
    pub config: Option<std::path::PathBuf>,
}

/// The arguments as given (for messages that name the `--config` file).
pub static ARGS: OnceLock<Vec<std::ffi::OsString>> = OnceLock::new();

/// Whether subcommand `sub` takes the flag `--long`.
pub fn takes_flag(sub: &str, long: &str) -> bool {
    use clap::CommandFactory;
    // Built once: a sweep asks for every flag of every combination it checks.
    static FLAGS: OnceLock<std::collections::HashSet<(String, String)>> = OnceLock::new();
    FLAGS
        .get_or_init(|| {
            Cli::command()
                .get_subcommands()
                .flat_map(|c| {
                    let name = c.get_name().to_string();
                    c.get_arguments()
                        .filter_map(|a| a.get_long())
                        .map(move |l| (name.clone(), l.to_string()))
                        .collect::<Vec<_>>()
                })
                .collect()
        })
        .contains(&(sub.to_string(), long.to_string()))
}

#[derive(Subcommand)]
pub enum Command {
    /// Plan a path on a world file and print it (a summary, or JSON with --json).
    Plan(plan::PlanArgs),
    /// Plan, then drive the plan with a simulated differential-drive robot (rapier) and
    /// pure pursuit, checking every step for collisions (parry).
    Simulate(simulate::SimulateArgs),
    /// Run the paper's experiment: PPACO vs HACO with 5 and 10 ants over seeds; print
    /// Table 1 and write Figs. 8-10.
    Paper(paper::PaperArgs),
    /// Run many (world or scenario) x seed pairs headless, in parallel, into a JSONL file,
    /// with a summary per input.
    Batch(batch::BatchArgs),
    /// Join JSONL result files (batch shards) and print their summary.
    Merge(batch::MergeArgs),
    /// Check paths from any planner (antnav, Nav2, OMPL, CSV) against a world: inside it,
    /// from start to goal, the robot's disc clear of every collider (exact, parry).
    Validate(validate::ValidateArgs),
    /// Compare planners (HACO, A*, Theta*, the exact optimum) on worlds and benchmark maps.
    Bench(bench::BenchArgs),
}

/// The `--config` file named on the command line, for messages.
pub fn config_path() -> Option<String> {
    let raw: Vec<String> = ARGS
        .get()
        .map(|a| a.iter().map(|a| a.to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    raw.iter().enumerate().find_map(|(i, a)| {
        if a == "--config" {
            raw.get(i + 1).cloned()
        } else {
            a.strip_prefix("--config=").map(str::to_string)
        }
    })
}

impl Command {
    /// Put the `--config` file's settings under the subcommand's flags.
    fn set_file(&mut self, settings: antnav::settings::Settings) {
        match self {
            Command::Plan(a) => a.flags.file = settings,
            Command::Simulate(a) => a.flags.file = settings,
            Command::Batch(a) => a.flags.file = settings,
            Command::Bench(a) => a.flags.file = settings,
            Command::Validate(a) => a.file = settings,
            Command::Paper(_) | Command::Merge(_) => {}
        }
    }
}

/// The unit the text output prints after a length: ` m` for a world in metres (`units =
/// "m"`, a ROS map), nothing where the world file names no unit.
pub fn unit(units: Option<&str>) -> String {
    units.map_or(String::new(), |u| format!(" {u}"))
}

/// The command line as clap sees it: a value may be negative (`--cell -1` reaches the
/// flag's own check, which names the valid range, instead of clap's tip to write `-- -1`,
/// which would make it a positional argument), and a point's may start with a minus
/// (`--start -1,2`).
fn command() -> clap::Command {
    use clap::CommandFactory;
    Cli::command().mut_subcommands(|c| {
        c.mut_args(|a| {
            if a.get_long().is_none() || !a.get_action().takes_values() {
                return a;
            }
            let point = a
                .get_value_names()
                .is_some_and(|v| v.iter().any(|n| *n == "X,Y" || *n == "C,R"));
            a.allow_negative_numbers(true).allow_hyphen_values(point)
        })
    })
}

/// Parse a command line (the program's name first) as [`command`] reads it.
pub fn parse<I, T>(argv: I) -> Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    command()
        .try_get_matches_from(argv)
        .and_then(|m| <Cli as clap::FromArgMatches>::from_arg_matches(&m))
}

/// Parse the process arguments, run, and return the exit code.
pub fn main() -> i32 {
    let argv: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let _ = ARGS.set(argv.clone());
    let cli = match parse(argv) {
        Ok(c) => c,
        Err(e) => {
            // clap's own message (help and version on stdout), with the offending argument
            // escaped like everything else.
            let text = e.render().to_string();
            if e.use_stderr() {
                errln!("{}", text.trim_end());
                return Exit::Input.code();
            }
            outln!("{}", text.trim_end());
            return Exit::Ok.code();
        }
    };
    let mut command = cli.command;
    if let Some(file) = &cli.config {
        match config::settings(file) {
            Ok(settings) => command.set_file(settings),
            Err(e) => {
                errln!("antnav: error: {e}");
                return e.exit_code();
            }
        }
    }
    let outcome = match command {
        Command::Plan(args) => plan::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Paper(args) => paper::run(&args).map(|()| Exit::Ok.code()),
        Command::Batch(args) => batch::run(&args).map(|()| Exit::Ok.code()),
        Command::Merge(args) => batch::merge(&args).map(|()| Exit::Ok.code()),
        Command::Bench(args) => bench::run(&args).map(|()| Exit::Ok.code()),
        Command::Validate(args) => validate::run(&args),
    };
    // The one place an error is printed and mapped to its exit code.
    let code = match outcome {
        Ok(code) => code,
        Err(e) => {
            errln!("antnav: error: {e}");
            e.exit_code()
        }
    };
    match STDOUT_ERROR.get() {
        Some(e) => {
            errln!("antnav: error: cannot write to stdout: {e}");
            if code == Exit::Ok.code() {
                Exit::Input.code()
            } else {
                code
            }
        }
        None => code,
    }
}

/// The seeds of `--seeds`, one grammar in every command
/// ([`antnav::runs::batch::parse_seed_range`]): `N` (seeds 1..N), `A..B` or `A..=B` (both
/// ends included). A range: `batch` never lists it.
#[derive(Debug, Clone)]
pub struct SeedList(pub antnav::runs::batch::SeedRange);

impl SeedList {
    /// The seeds, listed (`paper` and `bench` run each).
    pub fn to_vec(&self) -> Vec<u64> {
        self.0.iter().collect()
    }
}

fn parse_seed_list(s: &str) -> std::result::Result<SeedList, String> {
    antnav::runs::batch::parse_seed_range(s).map(SeedList)
}

/// The value parser of a library setting picked by name ([`antnav::Named`]): its names as
/// the possible values, each with its help (the variant's doc comment, as clap's derive
/// shows it), so only the binary depends on clap.
pub fn named<T: antnav::Named>() -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    let values = T::VALUES.iter().map(|&(_, name, help)| {
        let help = help.trim();
        clap::builder::PossibleValue::new(name).help(help.strip_suffix('.').unwrap_or(help))
    });
    clap::builder::PossibleValuesParser::new(values)
        .map(|s: String| T::from_name(&s).expect("clap admits only the listed names"))
}
