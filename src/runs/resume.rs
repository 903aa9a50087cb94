//! Resuming a batch and merging its shards (issue #12): what is done, what is stale and
//! why, what is left; the parts' records joined and checked against the batch their
//! manifests describe. On top of [`super::batch`]'s records and runs, and
//! [`super::manifest`]'s side file.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::runs::batch::*;

pub use crate::runs::manifest::{Manifest, SweepParser, manifest_path, side_file};

/// The provenance of each combination of a batch's sweeps, by its index. The caller makes
/// them: a combination's settings are the batch's (the config file's and the flags',
/// [`crate::settings::Settings`]) with its swept values set.
pub trait Combinations: Sync {
    /// Combination `c`'s provenance; `Err` when its settings are refused.
    fn provenance(&self, c: u64) -> Result<Arc<Provenance>>;
}

/// Why record `r` is not a run of the batch as it is now (`product`, each combination's
/// provenance from `combos`), or `None` when it is: resume reuses only the records made the
/// same way (issue #12).
pub fn stale_reason(
    product: &Product,
    combos: &dyn Combinations,
    r: &RunRecord,
) -> Option<&'static str> {
    match product.combination_of(&r.params) {
        None => Some("of other --sweep values"),
        Some(c) => match combos.provenance(c) {
            Ok(p) => p.mismatch(r),
            Err(_) => Some("made with settings this batch refuses"),
        },
    }
}

/// A batch's results file opened to resume the batch: locked, read, and its records sorted
/// into those to reuse and those made another way (stale).
pub struct Resume {
    /// Appends the runs still to do; the file stays locked while it lives.
    pub appender: Appender,
    /// The records made the way the batch is now, in file order.
    pub done: Vec<RunRecord>,
    /// The records made another way, to set aside and run again.
    pub stale: Vec<RunRecord>,
    /// Why they are stale ([`stale_reason`]), each reason once, sorted.
    pub why: Vec<&'static str>,
    out: PathBuf,
}

impl Resume {
    /// Lock `out` before reading it (a second batch on it is refused), read it, and sort its
    /// records by [`stale_reason`] (in parallel, in the current rayon pool). `Err` naming the
    /// first line that is not a record, with its line and column: it is neither dropped nor
    /// cut off by rewriting the file, the user decides.
    pub fn open(out: &Path, product: &Product, combos: &dyn Combinations) -> Result<Resume> {
        let appender = Appender::open(out)?;
        let records = read_to_resume(out)?;
        let (done, stale): (Vec<RunRecord>, Vec<RunRecord>) = records
            .into_par_iter()
            .partition(|r| stale_reason(product, combos, r).is_none());
        let mut why: Vec<&'static str> = stale
            .iter()
            .filter_map(|r| stale_reason(product, combos, r))
            .collect();
        why.sort();
        why.dedup();
        Ok(Resume {
            appender,
            done,
            stale,
            why,
            out: out.to_path_buf(),
        })
    }

    /// What differs between the batch as its earlier manifest has it and as it is now
    /// (`now`): the settings (compared at the precision they were written with, see
    /// [`settings_diff`]), antnav's version, each input's content. Empty when the manifest
    /// cannot be read: it only explains, the records' own hashes decide, and it is written
    /// anew.
    pub fn differences(&self, now: &Provenance) -> Vec<String> {
        let Some(old) = Manifest::read(&manifest_path(&self.out)).ok().flatten() else {
            return Vec::new();
        };
        let mut diff = settings_diff(&old.settings, &now.settings);
        if diff.is_empty() && old.settings_sha256 != now.settings_sha256 && old.settings.is_object()
        {
            diff.push(
                "no setting differs in value: they were recorded at another precision".into(),
            );
        }
        if old.antnav_version != now.antnav_version {
            diff.push(format!(
                "antnav version: {} -> {}",
                old.antnav_version, now.antnav_version
            ));
        }
        for (input, sha) in &now.inputs {
            if old.inputs.get(input).is_some_and(|was| was != sha) {
                diff.push(format!("{input}: its content changed"));
            }
        }
        diff
    }

    /// Where the stale records go: `<out>.stale.jsonl`.
    pub fn aside_path(&self) -> PathBuf {
        side_file(&self.out, "stale.jsonl")
    }

    /// Move the stale records to [`Resume::aside_path`]: appended there and synced before
    /// the results file keeps only the others, so nothing is lost.
    pub fn set_aside(&self) -> Result<()> {
        self.appender
            .replace(&self.done, &self.stale, &self.aside_path())
    }

    /// The runs of `shard` still to do, the records reused left out.
    pub fn pending(&self, product: &Product, shard: Option<(usize, usize)>) -> Pending {
        let done: HashSet<u64> = self
            .done
            .iter()
            .filter_map(|r| product.index_of_record(r))
            .collect();
        let already = done.iter().filter(|&&i| in_shard(shard, i)).count() as u64;
        Pending {
            todo: shard_len(product.len(), shard),
            already,
            done,
            shard,
        }
    }

    /// The records reused that are of `shard`'s runs, for its summary (the records of other
    /// runs stay in the file, out of the summary).
    pub fn into_shard_records(
        self,
        product: &Product,
        shard: Option<(usize, usize)>,
    ) -> Vec<RunRecord> {
        self.done
            .into_iter()
            .filter(|r| {
                product
                    .index_of_record(r)
                    .is_some_and(|i| in_shard(shard, i))
            })
            .collect()
    }
}

/// The records of a results file to resume. A line cut off at the end was cut from the file
/// when it was opened ([`Appender::open`]); one still there ends with a newline, so the next
/// run's line would follow it: it is a bad line too.
fn read_to_resume(out: &Path) -> Result<Vec<RunRecord>> {
    let mut read = read_records_checked(out)?;
    if let Some(line) = read.torn_last {
        read.bad.push(BadLine {
            line,
            column: 1,
            what: "a line cut off".into(),
        });
    }
    let Some(b) = read.bad.first() else {
        return Ok(read.records);
    };
    Err(Error::Input {
        file: Some(out.to_path_buf()),
        location: Some(crate::error::Location {
            line: b.line,
            column: b.column,
        }),
        what: format!(
            "not a run record: {}{}; repair or remove the line, then run again",
            b.what,
            if read.bad.len() > 1 {
                format!(" ({} such lines)", read.bad.len())
            } else {
                String::new()
            }
        ),
    })
}

/// The runs of a shard still to do ([`Resume::pending`]).
#[derive(Debug, Clone)]
pub struct Pending {
    /// How many runs the shard has.
    pub todo: u64,
    /// How many of them are done already.
    pub already: u64,
    done: HashSet<u64>,
    shard: Option<(usize, usize)>,
}

impl Pending {
    /// How many are left to run.
    pub fn left(&self) -> u64 {
        self.todo - self.already
    }

    /// The indices of the runs left, in the product, each decoded as it is run: never a
    /// list of them.
    pub fn runs(&self) -> impl ParallelIterator<Item = u64> + '_ {
        (0..self.todo)
            .into_par_iter()
            .map(|j| shard_index(self.shard, j))
            .filter(|i| !self.done.contains(i))
    }
}

/// How many runs outside the batch, or missing from it, [`merge`] names (the rest are
/// counted).
pub const NAMED_RUNS: usize = 10;

/// The parts of a batch, joined by [`merge`]: each run once, and what was left out, and why.
#[derive(Debug, Clone)]
pub struct Merged {
    /// The runs, each once (its first record read), sorted by [`run_key`].
    pub records: Vec<RunRecord>,
    /// How many records the parts had.
    pub read: usize,
    /// Lines that are not records, by file, in file order.
    pub bad: Vec<(PathBuf, BadLine)>,
    /// Last lines cut off (a run killed while its line was written), by file and line.
    pub torn: Vec<(PathBuf, usize)>,
    /// How many records are of runs the batch does not have (left out).
    pub outside: usize,
    /// The first [`NAMED_RUNS`] of them: `input seed S [params] (file)`.
    pub outside_named: Vec<String>,
    /// How many records are of a run already in (left out).
    pub twice: usize,
    /// The batch the parts' manifests describe, if one does.
    pub batch: Option<MergedBatch>,
}

/// The batch a merge's parts describe, and the runs of it no part has.
#[derive(Debug, Clone)]
pub struct MergedBatch {
    /// The manifest that describes it (the first part's that has one).
    pub manifest: PathBuf,
    /// How many runs the batch has.
    pub runs: u64,
    /// How many of them are in none of the parts.
    pub missing: u64,
    /// The first [`NAMED_RUNS`] of those ([`Product::label`]), found without listing the
    /// batch: at most as many steps as there are records, and ten.
    pub missing_named: Vec<String>,
}

/// Join the results files of a batch's parts (shards, or runs of it): `Err` when a part is
/// missing (a batch's own results file may not exist yet, which resuming allows; a part
/// must), when parts are of different batches (naming both files and what differs), or
/// when a part's manifest is not one. Each record is checked against the batch the
/// manifests describe; `parse_sweep` reads the sweeps of a manifest of an antnav before
/// issue #41.
pub fn merge(files: &[PathBuf], parse_sweep: SweepParser) -> Result<Merged> {
    let mut agree = Agreement::default();
    let mut parts = Parts::default();
    for f in files {
        parts.read(f, &mut agree, parse_sweep)?;
    }
    Ok(parts.join())
}

/// What each record's or manifest's provenance was first seen as, and in which file: parts
/// of different batches do not merge.
#[derive(Default)]
struct Agreement {
    first: HashMap<String, (String, PathBuf)>,
}

impl Agreement {
    /// `Err` when `what` was seen as another value than `value` in an earlier file.
    fn check(&mut self, what: String, value: String, file: &Path) -> Result<()> {
        match self.first.get(&what) {
            Some((v, f)) if *v != value => Err(Error::input(format!(
                "{} and {} are parts of different batches: their {what} differ ({v} against \
                 {value}); merge the parts of one batch",
                f.display(),
                file.display()
            ))),
            Some(_) => Ok(()),
            None => {
                self.first.insert(what, (value, file.to_path_buf()));
                Ok(())
            }
        }
    }
}

/// The parts read so far.
#[derive(Default)]
struct Parts {
    /// The batch the parts describe, and which manifest says so.
    expected: Option<(Product, PathBuf)>,
    /// Every record read, with the file it is in.
    records: Vec<(RunRecord, PathBuf)>,
    bad: Vec<(PathBuf, BadLine)>,
    torn: Vec<(PathBuf, usize)>,
}

impl Parts {
    /// Read part `f`: its manifest (checked against the others') and its records (each's
    /// provenance checked against the others').
    fn read(&mut self, f: &Path, agree: &mut Agreement, parse_sweep: SweepParser) -> Result<()> {
        if let Err(source) = std::fs::metadata(f) {
            return Err(Error::Io {
                path: f.to_path_buf(),
                source,
            });
        }
        let manifest = manifest_path(f);
        if let Some(m) = Manifest::read(&manifest)?
            && let Some(product) = m.product(&manifest, parse_sweep)?
        {
            agree.check(
                "batch (inputs, seeds, sweeps)".into(),
                product.description().to_string(),
                f,
            )?;
            // As JSON, quoted: the message says what differs as the manifests have it.
            let sha = serde_json::Value::String(m.settings_sha256).to_string();
            agree.check("settings".into(), sha, f)?;
            if self.expected.is_none() {
                self.expected = Some((product, manifest));
            }
        }
        let part = read_records_checked(f)?;
        self.bad
            .extend(part.bad.into_iter().map(|b| (f.to_path_buf(), b)));
        self.torn
            .extend(part.torn_last.map(|l| (f.to_path_buf(), l)));
        for r in part.records {
            if let Some(v) = &r.antnav_version {
                agree.check("antnav versions".into(), v.clone(), f)?;
            }
            if let Some(sha) = &r.input_sha256 {
                agree.check(format!("contents of {}", r.input), sha.clone(), f)?;
            }
            if let Some(sha) = &r.settings_sha256 {
                let what = format!("settings ({})", params_label(&r.params));
                agree.check(what, sha.clone(), f)?;
            }
            self.records.push((r, f.to_path_buf()));
        }
        Ok(())
    }

    /// The records joined: each checked against the batch its manifest describes (a run of
    /// another batch, a seed, an input or swept values it does not have, is not one of its
    /// runs), the same run twice counted once.
    fn join(self) -> Merged {
        let mut m = Merged {
            records: Vec::new(),
            read: self.records.len(),
            bad: self.bad,
            torn: self.torn,
            outside: 0,
            outside_named: Vec::new(),
            twice: 0,
            batch: None,
        };
        let mut seen = HashSet::new();
        let mut in_batch: HashSet<u64> = HashSet::new();
        for (r, file) in self.records {
            if let Some((product, _)) = &self.expected {
                let Some(i) = product.index_of_record(&r) else {
                    m.outside += 1;
                    if m.outside_named.len() < NAMED_RUNS {
                        m.outside_named.push(outside_label(&r, &file));
                    }
                    continue;
                };
                in_batch.insert(i);
            }
            if seen.insert(run_key(&r)) {
                m.records.push(r);
            } else {
                m.twice += 1;
            }
        }
        m.records.sort_by_key(run_key);
        m.batch = self
            .expected
            .map(|(product, manifest)| missing_runs(&product, &in_batch, manifest));
        m
    }
}

/// A record outside the batch as a person reads it: `input seed S [params] (file)`.
fn outside_label(r: &RunRecord, file: &Path) -> String {
    let params = params_label(&r.params);
    format!(
        "{} seed {}{} ({})",
        r.input,
        r.seed,
        if params.is_empty() {
            String::new()
        } else {
            format!(" [{params}]")
        },
        file.display()
    )
}

/// The runs of `product` not in `in_batch`: how many, and the first few by their labels.
fn missing_runs(product: &Product, in_batch: &HashSet<u64>, manifest: PathBuf) -> MergedBatch {
    let missing = product.len() - in_batch.len() as u64;
    let missing_named = if missing == 0 {
        Vec::new()
    } else {
        (0..product.len())
            .filter(|i| !in_batch.contains(i))
            .take(NAMED_RUNS)
            .map(|i| product.label(i))
            .collect()
    };
    MergedBatch {
        manifest,
        runs: product.len(),
        missing,
        missing_named,
    }
}

#[cfg(test)]
mod resume_merge_tests {
    use super::*;
    use std::collections::BTreeMap;

    /// The fixtures' parts (tests/data/manifest: shards 1/2 and 2/2 of worlds/u_trap.toml,
    /// seeds 1..2, planner.ants=6,7, written by `antnav batch` before the manifest was typed),
    /// copied into `dir` as `names`, with their manifests (`before41`'s for its name).
    fn parts(dir: &Path, names: &[(&str, &str)]) -> Vec<PathBuf> {
        let data = Path::new("tests/data/manifest");
        names
            .iter()
            .map(|(records, manifest)| {
                let to = dir.join(format!("{manifest}.jsonl"));
                std::fs::copy(data.join(format!("{records}.jsonl")), &to).unwrap();
                let m = format!("{manifest}.jsonl.settings.json");
                std::fs::copy(data.join(&m), dir.join(&m)).unwrap();
                to
            })
            .collect()
    }

    fn no_text_sweeps(_: &str) -> Result<Axis> {
        Err(Error::input("no sweeps as text here"))
    }

    fn int_sweep(text: &str) -> Result<Axis> {
        let (key, values) = text.split_once('=').unwrap();
        Ok(Axis {
            key: key.into(),
            values: values
                .split(',')
                .map(|v| v.parse::<i64>().unwrap().into())
                .collect(),
        })
    }

    #[test]
    fn merge_joins_the_parts_and_names_the_runs_none_has() {
        let dir = tempfile::tempdir().unwrap();
        let files = parts(dir.path(), &[("part1", "part1"), ("part2", "part2")]);
        let m = merge(&files[..1], &no_text_sweeps).unwrap();
        let b = m.batch.as_ref().unwrap();
        assert_eq!((m.records.len(), m.read, b.runs, b.missing), (2, 2, 4, 2));
        assert_eq!(
            b.missing_named,
            [
                "worlds/u_trap.toml seed 2 [planner.ants=6]",
                "worlds/u_trap.toml seed 2 [planner.ants=7]"
            ]
        );
        assert_eq!(b.manifest, manifest_path(&files[0]));
        // Both parts, one of them twice: each run once, in run order.
        let all = [files.clone(), vec![files[0].clone()]].concat();
        let m = merge(&all, &no_text_sweeps).unwrap();
        assert_eq!((m.records.len(), m.read, m.twice), (4, 6, 2));
        assert_eq!(m.batch.unwrap().missing, 0);
        let keys: Vec<_> = m.records.iter().map(run_key).collect();
        let mut sorted = keys.clone();
        sorted.sort();
        assert_eq!(keys, sorted);
        // Written whole: they read back.
        let out = dir.path().join("all.jsonl");
        write_records(&out, &m.records).unwrap();
        assert_eq!(read_records(&out).unwrap(), m.records);
    }

    #[test]
    fn merge_reads_a_part_of_an_older_antnav_with_one_of_now() {
        let dir = tempfile::tempdir().unwrap();
        let files = parts(dir.path(), &[("part1", "before41"), ("part2", "part2")]);
        let m = merge(&files, &int_sweep).unwrap();
        assert_eq!((m.records.len(), m.batch.unwrap().missing), (4, 0));
        // Its sweeps as text need the caller's reader: its error is the manifest's.
        let e = merge(&files, &no_text_sweeps).unwrap_err().to_string();
        assert!(
            e.contains("before41.jsonl.settings.json: not a batch's settings: no sweeps as text"),
            "{e}"
        );
    }

    #[test]
    fn merge_refuses_parts_of_different_batches_and_leaves_out_other_runs() {
        let dir = tempfile::tempdir().unwrap();
        let files = parts(dir.path(), &[("part1", "part1"), ("part2", "part2")]);
        let m2 = manifest_path(&files[1]);
        let mut m = Manifest::read(&m2).unwrap().unwrap();
        m.settings_sha256 = "0".repeat(64);
        m.write(&m2).unwrap();
        let e = merge(&files, &no_text_sweeps).unwrap_err().to_string();
        assert!(
            e.contains("part1.jsonl and ")
                && e.contains(
                    "part2.jsonl are parts of different batches: their settings differ (\""
                )
                && e.contains(&format!("against \"{}\")", "0".repeat(64))),
            "{e}"
        );
        // A record of a seed the batch does not have, and a line that is no record.
        let text = std::fs::read_to_string(&files[0]).unwrap();
        let other = text
            .lines()
            .next()
            .unwrap()
            .replace("\"seed\":1", "\"seed\":9");
        std::fs::write(&files[0], format!("{text}{{\"input\":1}}\n{other}\n")).unwrap();
        let m = merge(&files[..1], &no_text_sweeps).unwrap();
        assert_eq!((m.records.len(), m.read, m.outside), (2, 3, 1));
        assert_eq!(
            m.outside_named,
            [format!(
                "worlds/u_trap.toml seed 9 [planner.ants=6] ({})",
                files[0].display()
            )]
        );
        assert_eq!(m.bad.len(), 1);
        assert_eq!((m.bad[0].0.clone(), m.bad[0].1.line), (files[0].clone(), 3));
        // A part that is not there.
        let gone = dir.path().join("gone.jsonl");
        let e = merge(&[files[0].clone(), gone], &no_text_sweeps).unwrap_err();
        assert!(matches!(e, Error::Io { ref path, .. } if path.ends_with("gone.jsonl")));
    }

    /// One combination, its provenance made by hand.
    struct One(Arc<Provenance>);

    impl Combinations for One {
        fn provenance(&self, _: u64) -> Result<Arc<Provenance>> {
            Ok(self.0.clone())
        }
    }

    fn provenance(jitter: f64) -> Provenance {
        let settings = serde_json::json!({"jitter": jitter, "planner": {"rho": 0.9}});
        Provenance {
            antnav_version: env!("CARGO_PKG_VERSION").into(),
            settings_sha256: sha256_hex(&[settings.to_string().as_bytes()]),
            settings,
            inputs: BTreeMap::from([("w.toml".to_string(), "ab".repeat(32))]),
        }
    }

    fn record(seed: u64, p: &Provenance) -> RunRecord {
        let mut r = RunRecord {
            input: "w.toml".into(),
            seed,
            reached_goal: true,
            collisions: 0,
            length: Some(1.0),
            plan_ms: 1.0,
            replans: 0,
            end_reason: "goal_reached".into(),
            time_s: Some(1.0),
            distance: Some(1.0),
            min_clearance: Some(1.0),
            jitter: 0.0,
            error: None,
            antnav_version: None,
            input_sha256: None,
            settings_sha256: None,
            params: Params::new(),
            replay: None,
            warnings: Vec::new(),
        };
        p.stamp(&mut r);
        r
    }

    #[test]
    fn resume_reuses_the_records_made_the_same_way_and_sets_the_others_aside() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r.jsonl");
        let (old, now) = (provenance(0.0), provenance(1.0));
        let product = Product::new(
            Vec::new(),
            vec!["w.toml".into()],
            SeedRange { first: 1, last: 4 },
        )
        .unwrap();
        Manifest::new(&old, &product, None)
            .write(&manifest_path(&out))
            .unwrap();
        write_records(&out, &[record(1, &now), record(2, &old), record(3, &now)]).unwrap();
        let combos = One(Arc::new(now.clone()));
        let resume = Resume::open(&out, &product, &combos).unwrap();
        assert_eq!(resume.done.len(), 2);
        assert_eq!(resume.stale, [record(2, &old)]);
        assert_eq!(resume.why, ["made with other settings"]);
        assert_eq!(resume.differences(&now), ["jitter: 0.0 -> 1.0"]);
        resume.set_aside().unwrap();
        assert_eq!(
            read_records(&resume.aside_path()).unwrap(),
            [record(2, &old)]
        );
        assert_eq!(read_records(&out).unwrap().len(), 2);
        let pending = resume.pending(&product, None);
        assert_eq!((pending.todo, pending.already, pending.left()), (4, 2, 2));
        let mut left: Vec<u64> = pending.runs().collect();
        left.sort();
        assert_eq!(left, [1, 3]);
        // Shard 2/2 has runs 1 and 3 (seeds 2 and 4), none done.
        let pending = resume.pending(&product, Some((2, 2)));
        assert_eq!((pending.todo, pending.already), (2, 0));
        assert_eq!(resume.into_shard_records(&product, Some((1, 2))).len(), 2);
    }

    #[test]
    fn resume_refuses_a_line_that_is_no_record_with_its_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r.jsonl");
        let p = provenance(0.0);
        let product = Product::new(
            Vec::new(),
            vec!["w.toml".into()],
            SeedRange { first: 1, last: 2 },
        )
        .unwrap();
        let line = crate::output::report_json_line(&record(1, &p)).unwrap();
        std::fs::write(&out, format!("{line}\n{{\"input\":1}}\n{line}\n")).unwrap();
        let combos = One(Arc::new(p));
        let e = Resume::open(&out, &product, &combos)
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.starts_with(&format!(
                "{}:2:10: not a run record: invalid type",
                out.display()
            )) && e.ends_with("; repair or remove the line, then run again"),
            "{e}"
        );
        // Left as it was: the user decides.
        assert!(
            std::fs::read_to_string(&out)
                .unwrap()
                .contains("{\"input\":1}")
        );
    }
}
