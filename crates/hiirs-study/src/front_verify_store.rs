//! The resumable part of a front's verification: the nonlinear figures of every design
//! already simulated, stored beside the search's checkpoint (`FILE.verify.json`) after each
//! design, so that `pareto --resume FILE --verify nonlinear` simulates only the designs not
//! yet done.
//!
//! Each design is keyed by the SHA-256 digest ([`content_digest`]) of everything its figures
//! depend on: the whole config of the design (every key, the design's values and the
//! `simulation.*` keys included), the seeds, the first seed and the duration; a design whose
//! key is absent is simulated. The file carries a digest of its content too, like the
//! checkpoint: a damaged or edited file is refused, naming it. Failed designs are not
//! stored (a resumed run tries them again). The file is written through
//! [`hiirs_files::atomic_write`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use hiirs_config::Config;
use hiirs_optim::verify::{content_digest, DIGEST_FIELD};
use hiirs_sim::compare::Figures;
use serde::{Deserialize, Serialize};

use crate::front_verify::{NonlinearFigures, VerifySettings};
use crate::StudyError;

/// What the store's `format` field says.
const FORMAT: &str = "hiirs front verification 1";
/// Largest store read (64 MiB: some 400 bytes a seed, far above any front the budget allows).
const MAX_STORE_BYTES: u64 = 64 * 1024 * 1024;

/// The store beside the search checkpoint `checkpoint`: `checkpoint.verify.json`.
///
/// ```
/// use hiirs_study::front_verify_store::store_path;
/// let p = store_path(std::path::Path::new("run/front.ckpt"));
/// assert_eq!(p, std::path::PathBuf::from("run/front.ckpt.verify.json"));
/// ```
pub fn store_path(checkpoint: &Path) -> PathBuf {
    let mut name = checkpoint.as_os_str().to_os_string();
    name.push(".verify.json");
    PathBuf::from(name)
}

/// Figures as the five numbers J1, J2, J3, bounce, roll.
type Stored = [f64; 5];

/// One design's stored figures.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Entry {
    mean: Stored,
    half_width: Stored,
    per_seed: Vec<Stored>,
    worst_energy_residual: f64,
}

impl Entry {
    fn of(n: &NonlinearFigures) -> Self {
        Entry {
            mean: n.mean.to_array(),
            half_width: n.half_width.to_array(),
            per_seed: n.per_seed.iter().map(|f| f.to_array()).collect(),
            worst_energy_residual: n.worst_energy_residual,
        }
    }

    fn figures(&self) -> NonlinearFigures {
        NonlinearFigures {
            mean: Figures::from_array(self.mean),
            half_width: Figures::from_array(self.half_width),
            per_seed: self
                .per_seed
                .iter()
                .copied()
                .map(Figures::from_array)
                .collect(),
            worst_energy_residual: self.worst_energy_residual,
        }
    }

    fn is_finite(&self) -> bool {
        let all = [&self.mean, &self.half_width]
            .into_iter()
            .chain(&self.per_seed);
        all.flatten().all(|v| v.is_finite()) && self.worst_energy_residual.is_finite()
    }
}

/// The file's content.
#[derive(Debug, Serialize, Deserialize)]
struct StoreFile {
    format: String,
    designs: BTreeMap<String, Entry>,
}

/// The finished designs of a verification, shared by the threads that simulate them.
#[derive(Debug)]
pub struct VerificationStore {
    path: PathBuf,
    designs: Mutex<BTreeMap<String, Entry>>,
}

impl VerificationStore {
    /// The store at `path`: its designs when the file exists, none otherwise. A file that
    /// is not a store, damaged or edited is bad input naming it.
    pub fn open(path: &Path) -> Result<Self, StudyError> {
        hiirs_files::check_writable(path)?;
        let designs = match std::fs::symlink_metadata(path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => BTreeMap::new(),
            _ => read(path)?,
        };
        Ok(Self {
            path: path.to_path_buf(),
            designs: Mutex::new(designs),
        })
    }

    /// The stored figures of the design keyed `key`.
    pub fn get(&self, key: &str) -> Option<NonlinearFigures> {
        let designs = self.designs.lock().unwrap_or_else(|p| p.into_inner());
        designs.get(key).map(Entry::figures)
    }

    /// Stores the figures of the design keyed `key` and rewrites the file (atomically).
    /// Figures that are not all finite are not stored.
    pub fn put(&self, key: &str, figures: &NonlinearFigures) -> Result<(), StudyError> {
        let entry = Entry::of(figures);
        if !entry.is_finite() {
            return Ok(());
        }
        let mut designs = self.designs.lock().unwrap_or_else(|p| p.into_inner());
        designs.insert(key.to_string(), entry);
        let file = StoreFile {
            format: FORMAT.into(),
            designs: designs.clone(),
        };
        let mut value = serde_json::to_value(&file)
            .map_err(|e| StudyError::Io(format!("cannot encode the verification: {e}")))?;
        let digest = content_digest(&value);
        value[DIGEST_FIELD] = serde_json::Value::String(digest);
        let text = serde_json::to_string(&value)
            .map_err(|e| StudyError::Io(format!("cannot encode the verification: {e}")))?;
        Ok(hiirs_files::atomic_write(&self.path, text.as_bytes())?)
    }
}

/// The designs of the store at `path`.
fn read(path: &Path) -> Result<BTreeMap<String, Entry>, StudyError> {
    let text = hiirs_files::read_bounded(path, MAX_STORE_BYTES, "the verification store")?;
    let bad = |why: &str| {
        StudyError::Input(format!(
            "{}: not a usable front verification store ({why}); remove it to simulate the \
             front again",
            path.display()
        ))
    };
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|_| bad("it is not its JSON"))?;
    let stored = value.get(DIGEST_FIELD).and_then(|d| d.as_str());
    if stored != Some(content_digest(&value).as_str()) {
        return Err(bad("its integrity digest does not match its content"));
    }
    let file: StoreFile = serde_json::from_value(value).map_err(|_| bad("unknown content"))?;
    if file.format != FORMAT {
        return Err(bad("written by another version"));
    }
    Ok(file.designs)
}

/// The key of a design's figures: the digest of its whole config and of the seeds, the
/// first seed and the duration.
pub fn design_key(design_config: &Config, settings: &VerifySettings) -> String {
    let value = serde_json::json!({
        "config": design_config.values(),
        "seeds": settings.seeds,
        "first_seed": settings.first_seed,
        "duration": settings.duration,
    });
    content_digest(&value)
}
