//! A batch's manifest, `<out>.settings.json`: what its runs were made with (antnav's version,
//! the settings, each input's hash) and what the batch is (its inputs, seeds, sweeps and
//! shard). `batch` writes it; `batch` reads the earlier one back to say why records are stale,
//! and `merge` reads each part's to check the parts are of one batch and to name the runs
//! none has.
//!
//! Its keys are a contract: the files of every earlier antnav are read (issue #12's without
//! `batch`; those before issue #41 with the seeds listed and the sweeps as `--sweep` gave
//! them), and keys this version does not know are ignored, so that a newer antnav may add
//! some. This is the one place that reads or writes it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Deserializer, Serialize};

use crate::error::{Error, Location, Result};
use crate::runs::batch::{Axis, Product, Provenance, SeedRange};

/// `results.jsonl` -> `results.jsonl.<suffix>`, beside it.
pub fn side_file(out: &Path, suffix: &str) -> PathBuf {
    let mut name = out.as_os_str().to_owned();
    name.push(".");
    name.push(suffix);
    PathBuf::from(name)
}

/// The manifest beside a batch's results: `<out>.settings.json`.
pub fn manifest_path(out: &Path) -> PathBuf {
    side_file(out, "settings.json")
}

/// Reads a sweep as an antnav before issue #41 wrote it (`planner.ants=5,10`). The caller
/// gives it: the text's grammar (value lists, points as `X,Y;X,Y`) is the command line's
/// `--sweep`, whose parser lives in the binary; the keys are [`crate::settings::KEYS`].
pub type SweepParser<'a> = &'a (dyn Fn(&str) -> Result<Axis> + Sync);

/// The side file. Fields in key order: serde_json writes a map's keys sorted, so the files
/// written before it was typed have their keys in this order, and so do the files written
/// now.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The antnav version that ran the batch.
    #[serde(deserialize_with = "antnav_version")]
    pub antnav_version: String,
    /// What the batch is; absent in the files of issue #12's antnav.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "batch"
    )]
    pub batch: Option<BatchManifest>,
    /// Input (as named on the command line) -> SHA-256 of its content.
    #[serde(deserialize_with = "inputs")]
    pub inputs: BTreeMap<String, String>,
    /// The first combination's settings ([`Provenance::settings`]), numbers exactly as they
    /// are (not rounded as reports are), so that they read back as the same settings.
    pub settings: serde_json::Value,
    /// SHA-256 of `settings` ([`Provenance::settings_sha256`]).
    #[serde(deserialize_with = "settings_sha256")]
    pub settings_sha256: String,
}

/// What a batch is: the description of its product of sweeps x inputs x seeds (never one
/// entry per run: a batch may have billions), and its shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchManifest {
    /// The inputs, as named on the command line.
    #[serde(deserialize_with = "batch_inputs")]
    pub inputs: Vec<String>,
    /// How many runs the whole batch has (every shard's); not read back: the product says.
    #[serde(default)]
    pub runs: u64,
    /// The seeds.
    #[serde(deserialize_with = "seeds")]
    pub seeds: Seeds,
    /// The shard this part ran, `K/N`; null for the whole batch.
    #[serde(default)]
    pub shard: Option<String>,
    /// The swept settings; null or absent for none.
    #[serde(default, deserialize_with = "sweep")]
    pub sweep: Vec<Sweep>,
}

/// A batch's seeds as a manifest has them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a seed range {\"first\": A, \"last\": B} or a list of seeds"
)]
pub enum Seeds {
    /// Every seed listed, as an antnav before issue #41 wrote them. Tried first: serde
    /// would read `[1, 5]` as the range 1..=5 (a struct from a sequence), and it is no range.
    Listed(Vec<u64>),
    /// `{"first": A, "last": B}`, as written since issue #41.
    Range(SeedRange),
}

/// One swept setting as a manifest has it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a sweep {\"key\": K, \"values\": [...]} or a sweep as --sweep gave it"
)]
pub enum Sweep {
    /// Its key and values, as written since issue #41.
    Axis(Axis),
    /// As `--sweep` gave it (`planner.ants=5,10`), as an antnav before issue #41 wrote it.
    Text(String),
}

/// A field's value, with its errors led by the field's name (serde names a field only when
/// it is missing).
fn named<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
    name: &str,
) -> std::result::Result<T, D::Error> {
    T::deserialize(d).map_err(|e| serde::de::Error::custom(format!("{name}: {e}")))
}

/// One `deserialize_with` function per field, each naming its field.
macro_rules! named_field {
    ($($f:ident: $t:ty = $name:literal;)*) => {$(
        fn $f<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<$t, D::Error> {
            named(d, $name)
        }
    )*};
}

named_field! {
    antnav_version: String = "antnav_version";
    batch: Option<BatchManifest> = "batch";
    inputs: BTreeMap<String, String> = "inputs";
    settings_sha256: String = "settings_sha256";
    batch_inputs: Vec<String> = "inputs";
    seeds: Seeds = "seeds";
}

/// The sweeps, null for none (as the code before the manifest was typed read it).
fn sweep<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Vec<Sweep>, D::Error> {
    named::<D, Option<Vec<Sweep>>>(d, "sweep").map(Option::unwrap_or_default)
}

impl Manifest {
    /// The manifest of a batch run with `provenance` (its first combination's), over
    /// `product`, the shard `shard` of it.
    pub fn new(provenance: &Provenance, product: &Product, shard: Option<(usize, usize)>) -> Self {
        Manifest {
            antnav_version: provenance.antnav_version.clone(),
            batch: Some(BatchManifest {
                inputs: product.inputs().to_vec(),
                runs: product.len(),
                seeds: Seeds::Range(product.seeds()),
                shard: shard.map(|(k, n)| format!("{k}/{n}")),
                sweep: product.axes().iter().cloned().map(Sweep::Axis).collect(),
            }),
            inputs: provenance.inputs.clone(),
            settings: provenance.settings.clone(),
            settings_sha256: provenance.settings_sha256.clone(),
        }
    }

    /// The manifest as written: pretty JSON.
    pub fn to_text(&self) -> Result<String> {
        serde_json::to_string_pretty(self)
            .map_err(|e| Error::output(format!("cannot encode the settings: {e}")))
    }

    /// Write it to `path`, whole or not at all.
    pub fn write(&self, path: &Path) -> Result<()> {
        crate::output::write_atomic(path, self.to_text()?.as_bytes())
    }

    /// The manifest in `text`, read from `path` (named in the errors). `Err` naming the file
    /// and the field (or the line and column, for text that is not JSON) when it is not one.
    pub fn parse(text: &str, path: &Path) -> Result<Manifest> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| Error::Input {
            file: Some(path.to_path_buf()),
            location: Some(Location {
                line: e.line(),
                column: e.column(),
            }),
            what: format!("not a batch's settings: {}", without_position(&e)),
        })?;
        Manifest::from_json(value).map_err(|e| e.in_file(path))
    }

    /// The manifest a JSON document is; `Err` naming the field when it is not one.
    pub fn from_json(value: serde_json::Value) -> Result<Manifest> {
        // From a value, not the text: serde's errors then have no position, which would be
        // the end of the enclosing object rather than the field's.
        serde_json::from_value(value)
            .map_err(|e| Error::input(format!("not a batch's settings: {e}")))
    }

    /// The manifest at `path`, for `merge`: `None` when there is none to go by (no file, one
    /// that cannot be read, or text that is not JSON: such a part is merged unchecked, as it
    /// was before the manifest was typed); `Err` naming the file and the field when it is
    /// JSON but not a manifest.
    pub fn read(path: &Path) -> Result<Option<Manifest>> {
        let Ok(text) = std::fs::read_to_string(path) else {
            return Ok(None);
        };
        let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else {
            return Ok(None);
        };
        Manifest::from_json(value)
            .map(Some)
            .map_err(|e| e.in_file(path))
    }

    /// The product the manifest describes (`None` when it describes none: issue #12's).
    /// `parse_sweep` reads the sweeps of an antnav before issue #41. `Err` naming the file
    /// (`path`) when the description is not one of a batch.
    pub fn product(&self, path: &Path, parse_sweep: SweepParser) -> Result<Option<Product>> {
        let Some(b) = &self.batch else {
            return Ok(None);
        };
        b.product(parse_sweep)
            .map(Some)
            .map_err(|what| Error::Input {
                file: Some(path.to_path_buf()),
                location: None,
                what: format!("not a batch's settings: {what}"),
            })
    }
}

impl BatchManifest {
    /// The product described: seeds as a range and sweeps as keys and values, or, written
    /// before issue #41, seeds listed (they must be a range) and sweeps as text.
    pub fn product(&self, parse_sweep: SweepParser) -> std::result::Result<Product, String> {
        let (seeds, axes) = match &self.seeds {
            Seeds::Range(range) => {
                let axes = self.sweep.iter().map(|s| match s {
                    Sweep::Axis(a) => Ok(a.clone()),
                    Sweep::Text(t) => Err(format!(
                        "sweep: {t:?} is text, which only goes with the seeds listed (an \
                         antnav before issue #41)"
                    )),
                });
                (*range, axes.collect::<std::result::Result<Vec<_>, _>>()?)
            }
            Seeds::Listed(list) => {
                let range = match (list.first(), list.last()) {
                    (Some(&first), Some(&last))
                        if last >= first && last - first + 1 == list.len() as u64 =>
                    {
                        SeedRange { first, last }
                    }
                    _ => return Err("its seeds are not a range".into()),
                };
                let axes = self.sweep.iter().map(|s| match s {
                    Sweep::Text(t) => parse_sweep(t).map_err(|e| e.to_string()),
                    Sweep::Axis(_) => Err("sweep: not text".to_string()),
                });
                (range, axes.collect::<std::result::Result<Vec<_>, _>>()?)
            }
        };
        Product::new(axes, self.inputs.clone(), seeds)
    }
}

/// A serde_json error's message without its ` at line L column C`, which the error's
/// location says.
fn without_position(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let tail = format!(" at line {} column {}", e.line(), e.column());
    text.strip_suffix(&tail).unwrap_or(&text).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixtures: `part1`, `part2` and `plain` written by `antnav batch` before the
    /// manifest was typed (`--seeds 1..2 --sweep planner.ants=6,7 --shard K/2`, and
    /// `--seeds 1..3`, on worlds/u_trap.toml); `before41` and `issue12` in the shapes the
    /// antnav of those issues wrote (seeds listed and sweeps as text, with an entry per
    /// combination; the provenance alone).
    fn fixture(name: &str) -> (PathBuf, String) {
        let path = PathBuf::from(format!("tests/data/manifest/{name}.jsonl.settings.json"));
        let text = std::fs::read_to_string(&path).unwrap();
        (path, text)
    }

    /// `--sweep` as the binary reads it, for the sweeps of `before41` (integers only).
    fn parse_sweep(text: &str) -> Result<Axis> {
        let (key, values) = text.split_once('=').ok_or_else(|| Error::input("no ="))?;
        let values = values
            .split(',')
            .map(|v| v.parse::<i64>().map(serde_json::Value::from))
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| Error::input(e.to_string()))?;
        Ok(Axis {
            key: key.into(),
            values,
        })
    }

    fn refusal(text: &str) -> String {
        let e = Manifest::parse(text, Path::new("p.jsonl.settings.json")).unwrap_err();
        assert!(matches!(e, Error::Input { .. }), "{e:?}");
        e.to_string()
    }

    #[test]
    fn reads_the_manifests_the_old_code_wrote_and_writes_them_byte_for_byte() {
        for name in ["part1", "part2", "plain"] {
            let (path, text) = fixture(name);
            let m = Manifest::parse(&text, &path).unwrap();
            assert_eq!(m.to_text().unwrap(), text, "{name}");
            assert_eq!(m.antnav_version, "0.1.0");
            assert_eq!(m.settings["planner"]["algo"], "haco");
            assert_eq!(m.settings_sha256.len(), 64);
            assert!(m.inputs.contains_key("worlds/u_trap.toml"));
        }
        let (path, text) = fixture("part1");
        let m = Manifest::parse(&text, &path).unwrap();
        let b = m.batch.as_ref().unwrap();
        assert_eq!(b.shard.as_deref(), Some("1/2"));
        assert_eq!(b.runs, 4);
        let p = m.product(&path, &parse_sweep).unwrap().unwrap();
        assert_eq!((p.len(), p.combinations()), (4, 2));
        assert_eq!(p.seeds(), SeedRange { first: 1, last: 2 });
        assert_eq!(p.label(1), "worlds/u_trap.toml seed 2 [planner.ants=6]");
        // Read back, it describes the same batch and is written as it was read.
        let again = Manifest::new(
            &Provenance {
                antnav_version: m.antnav_version.clone(),
                settings: m.settings.clone(),
                settings_sha256: m.settings_sha256.clone(),
                inputs: m.inputs.clone(),
            },
            &p,
            Some((1, 2)),
        );
        assert_eq!(again, m);
        assert_eq!(again.to_text().unwrap(), text);
    }

    #[test]
    fn reads_the_manifests_of_older_antnavs() {
        // Before issue #41: the same batch as part1, its seeds listed, its sweep as text,
        // keys no longer written (`sweep`, `combinations`) ignored.
        let (path, text) = fixture("before41");
        let old = Manifest::parse(&text, &path).unwrap();
        let (path1, text1) = fixture("part1");
        let now = Manifest::parse(&text1, &path1).unwrap();
        assert_eq!(
            old.product(&path, &parse_sweep).unwrap(),
            now.product(&path1, &parse_sweep).unwrap()
        );
        // Issue #12's: the provenance alone, no batch described.
        let (path, text) = fixture("issue12");
        let m = Manifest::parse(&text, &path).unwrap();
        assert_eq!(m.batch, None);
        assert_eq!(m.product(&path, &parse_sweep).unwrap(), None);
        assert_eq!(m.settings_sha256, now.settings_sha256);
        // A key a newer antnav may add is no error.
        let mut v: serde_json::Value = serde_json::from_str(&text1).unwrap();
        v["batch"]["new_key"] = serde_json::json!(1);
        v["new_key"] = serde_json::json!({"a": 1});
        assert_eq!(Manifest::from_json(v).unwrap(), now);
    }

    #[test]
    fn a_bad_manifest_is_refused_naming_its_file_and_field() {
        let (_, text) = fixture("part1");
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let with = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut v = v.clone();
            edit(&mut v);
            v.to_string()
        };
        let e = refusal(&with(&|v| v["settings_sha256"] = serde_json::json!(5)));
        assert!(
            e.starts_with("p.jsonl.settings.json: not a batch's settings: settings_sha256: ")
                && e.contains("invalid type: integer `5`"),
            "{e}"
        );
        let e = refusal(&with(&|v| v["batch"]["inputs"] = serde_json::json!(5)));
        assert!(e.contains("batch: inputs: invalid type"), "{e}");
        let e = refusal(&with(&|v| v["batch"]["seeds"] = serde_json::json!("1..2")));
        assert!(e.contains("batch: seeds: a seed range"), "{e}");
        let e = refusal(&with(&|v| v["inputs"] = serde_json::json!({"a": 1})));
        assert!(e.contains(": inputs: invalid type: integer"), "{e}");
        let e = refusal(&with(&|v| {
            v.as_object_mut().unwrap().remove("antnav_version");
        }));
        assert!(e.contains("missing field `antnav_version`"), "{e}");
        // Not JSON: where it stops being JSON.
        let e = refusal("{\n  \"antnav_version\": \"0.1.0\",\n  oops\n}");
        assert!(
            e.starts_with("p.jsonl.settings.json:3:3: not a batch's settings: key must be"),
            "{e}"
        );
        assert!(!e.contains("at line"), "{e}");
        // A description that is no batch's: seeds listed that are no range, a sweep as text
        // with a seed range, an input twice over no inputs.
        let path = Path::new("p.jsonl.settings.json");
        let product = |edit: &dyn Fn(&mut serde_json::Value)| {
            let m = Manifest::from_json(serde_json::from_str(&with(edit)).unwrap()).unwrap();
            m.product(path, &parse_sweep).unwrap_err().to_string()
        };
        let e = product(&|v| v["batch"]["seeds"] = serde_json::json!([1, 5]));
        assert_eq!(
            e,
            "p.jsonl.settings.json: not a batch's settings: its seeds are not a range"
        );
        let e = product(&|v| v["batch"]["sweep"] = serde_json::json!(["planner.ants=6,7"]));
        assert!(e.contains("sweep: \"planner.ants=6,7\" is text"), "{e}");
        let e = product(&|v| {
            v["batch"]["seeds"] = serde_json::json!([1, 2]);
            v["batch"]["sweep"] = serde_json::json!(["planner.ants=6,six"]);
        });
        assert!(
            e.starts_with("p.jsonl.settings.json: not a batch's settings: invalid digit"),
            "{e}"
        );
        let e = product(&|v| v["batch"]["inputs"] = serde_json::json!([]));
        assert!(e.ends_with("not a batch's settings: no inputs"), "{e}");
    }

    #[test]
    fn merge_reads_a_manifest_that_is_not_json_as_none() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.settings.json");
        assert_eq!(Manifest::read(&p).unwrap(), None);
        std::fs::write(&p, "not json").unwrap();
        assert_eq!(Manifest::read(&p).unwrap(), None);
        std::fs::write(&p, "{\"settings_sha256\": 1}").unwrap();
        let e = Manifest::read(&p).unwrap_err().to_string();
        assert!(e.starts_with(&p.display().to_string()), "{e}");
        let (_, text) = fixture("plain");
        std::fs::write(&p, &text).unwrap();
        assert!(Manifest::read(&p).unwrap().is_some());
        assert_eq!(
            manifest_path(Path::new("a/r.jsonl")),
            Path::new("a/r.jsonl.settings.json")
        );
    }
}
