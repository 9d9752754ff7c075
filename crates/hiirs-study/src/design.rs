//! The one "apply a design and evaluate it": a base [`Config`], values for some of its keys,
//! validated, evaluated on the road of the base config — or on the design's own road when a
//! varied key changes the road, the band or the integration.

use std::borrow::Cow;
use std::collections::BTreeMap;

use hiirs_config::Config;
use hiirs_model::{HalfCar, HiirsModel, SuspensionKind};
use hiirs_spectra::{Evaluator, Indices};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::progress::Progress;
use crate::StudyError;

/// A design: config keys with their values, in variable order.
pub type Design = Vec<(String, f64)>;

/// `key=value, key=value` of a design.
pub fn design_text(design: &[(String, f64)]) -> String {
    design
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether a key changes the road, the band or the integration (so that a design varying it
/// needs its own evaluator).
pub fn changes_road(key: &str) -> bool {
    key.starts_with("road.") || key.starts_with("integration.") || key.starts_with("band.")
}

/// Evaluates designs that vary some keys of a base config. Built once, shared by threads:
/// the evaluator of the base road is built once unless a varied key changes the road.
#[derive(Debug, Clone)]
pub struct DesignEvaluator {
    base: Config,
    shared: Evaluator,
    own_road: bool,
}

impl DesignEvaluator {
    /// An evaluator of designs varying `keys` of `base` (which must validate).
    pub fn new(base: &Config, keys: &[String]) -> Result<Self, StudyError> {
        base.validate()?;
        Ok(Self {
            shared: base.evaluator()?,
            own_road: keys.iter().any(|k| changes_road(k)),
            base: base.clone(),
        })
    }

    /// The base config.
    pub fn base(&self) -> &Config {
        &self.base
    }

    /// The evaluator of the base road.
    pub fn evaluator(&self) -> &Evaluator {
        &self.shared
    }

    /// The base config with numeric values applied, validated.
    pub fn config_of(&self, design: &[(String, f64)]) -> Result<Config, StudyError> {
        let mut config = self.base.clone();
        for (k, v) in design {
            config.set_value(k, *v)?;
        }
        config.validate()?;
        Ok(config)
    }

    /// The base config with values given as text (e.g. `road.class = C`), validated.
    pub fn config_of_text(&self, keys: &[String], values: &[String]) -> Result<Config, StudyError> {
        let mut config = self.base.clone();
        for (key, value) in keys.iter().zip(values) {
            config.set(key, value)?;
        }
        config.validate()?;
        Ok(config)
    }

    /// Whether a config evaluates on the base road: the evaluator depends only on the road,
    /// the band and the tolerance, so a design whose varied road keys keep the base's values
    /// (e.g. a batch row repeating the base speed) shares it.
    pub fn same_road(&self, config: &Config) -> bool {
        !self.own_road
            || (config.road == self.base.road
                && config.band == self.base.band
                && config.tolerance.to_bits() == self.base.tolerance.to_bits())
    }

    /// The evaluator of a config made by [`Self::config_of`]: the shared one when
    /// [`Self::same_road`], else one built for the config's own road (its road spectrum and
    /// coherence table cost several evaluations, so only those rows pay for them).
    pub fn evaluator_for(&self, config: &Config) -> Result<Cow<'_, Evaluator>, StudyError> {
        if self.same_road(config) {
            Ok(Cow::Borrowed(&self.shared))
        } else {
            Ok(Cow::Owned(config.evaluator()?))
        }
    }

    /// The indices of a suspension of a config made by [`Self::config_of`].
    pub fn evaluate(&self, config: &Config, kind: SuspensionKind) -> Result<Indices, StudyError> {
        evaluate_on(&*self.evaluator_for(config)?, config, kind)
    }

    /// The indices of a design of one suspension; errors name the design.
    pub fn evaluate_design(
        &self,
        kind: SuspensionKind,
        design: &[(String, f64)],
    ) -> Result<Indices, StudyError> {
        self.config_of(design)
            .and_then(|c| self.evaluate(&c, kind))
            .map_err(|e| e.context(&format!("{} design {}", kind.label(), design_text(design))))
    }
}

/// Evaluates one suspension of a config on its own road.
pub fn evaluate(config: &Config, kind: SuspensionKind) -> Result<Indices, StudyError> {
    config.validate()?;
    evaluate_on(&config.evaluator()?, config, kind)
}

/// The indices of one suspension of a validated `config` on the road of `road`: the HIIRS by
/// the model `hiirs.model` names (the linear impedance chain, docs/model.md §4, or the
/// equivalent-linear rectified circuit, §10, whose fixed-point iterations the indices carry),
/// TS and ARB by their linear model.
pub fn evaluate_on(
    road: &Evaluator,
    config: &Config,
    kind: SuspensionKind,
) -> Result<Indices, StudyError> {
    if kind == SuspensionKind::Hiirs && config.hiirs_model == HiirsModel::Equivalent {
        let circuit = config.simulation.circuit();
        let (strut, e) = road.equivalent_strut(&config.vehicle, &config.hiirs, &circuit)?;
        // The roll gradient of the struts at their fixed point (docs/model.md §11).
        let car = HalfCar::with_equivalent(config.vehicle, config.hiirs, strut)
            .map_err(hiirs_spectra::SpectraError::from)?;
        let mut indices = e.indices;
        indices.roll_gradient = hiirs_spectra::cornering::roll_gradient_index(&car)?;
        return Ok(indices);
    }
    Ok(road.evaluate(&config.half_car(kind)?)?)
}

/// The car of one suspension of a validated `config` by its model: for the HIIRS with
/// `hiirs.model = "equivalent"`, the equivalent struts at their fixed point on `road`.
pub fn half_car_on(
    road: &Evaluator,
    config: &Config,
    kind: SuspensionKind,
) -> Result<HalfCar, StudyError> {
    if kind == SuspensionKind::Hiirs && config.hiirs_model == HiirsModel::Equivalent {
        let circuit = config.simulation.circuit();
        let (strut, _) = road.equivalent_strut(&config.vehicle, &config.hiirs, &circuit)?;
        return Ok(
            HalfCar::with_equivalent(config.vehicle, config.hiirs, strut)
                .map_err(hiirs_spectra::SpectraError::from)?,
        );
    }
    Ok(config.half_car(kind)?)
}

/// An evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignPoint {
    /// Config keys and values.
    #[serde(with = "design_map")]
    pub design: Design,
    /// All indices.
    #[serde(with = "crate::indices_json")]
    pub indices: Indices,
}

/// A design as a JSON object keyed by config keys (in key order).
pub mod design_map {
    use super::*;
    use serde::{Deserializer, Serializer};

    /// Serialises a design as a map.
    pub fn serialize<S: Serializer>(design: &[(String, f64)], s: S) -> Result<S::Ok, S::Error> {
        let map: BTreeMap<&str, f64> = design.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        map.serialize(s)
    }

    /// Reads a design from a map.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Design, D::Error> {
        let map = BTreeMap::<String, f64>::deserialize(d)?;
        Ok(map.into_iter().collect())
    }
}

/// One evaluated row of a batch: per suspension, its indices.
pub type BatchRow = Result<Vec<(SuspensionKind, Indices)>, StudyError>;

/// Evaluates a batch of designs given as text values of `keys` (one row per design), each
/// for every suspension of `kinds`, on all cores; results in row order. `progress` advances
/// once per row. A row with the wrong number of values, a bad value or a failed evaluation
/// is an error of that row only.
pub fn evaluate_batch(
    base: &Config,
    keys: &[String],
    rows: &[Vec<String>],
    kinds: &[SuspensionKind],
    progress: &dyn Progress,
) -> Result<Vec<BatchRow>, StudyError> {
    check_columns(base, keys)?;
    let evaluator = DesignEvaluator::new(base, keys)?;
    progress.stage("evaluating designs", rows.len() as u64);
    Ok(evaluate_batch_with(&evaluator, keys, rows, kinds, progress))
}

/// [`evaluate_batch`] on an evaluator built before by `DesignEvaluator::new(base, keys)`
/// for columns checked by [`check_columns`]: a front end that reads a batch in chunks
/// builds the road's tables once. `progress` advances once per row (no stage is reported).
pub fn evaluate_batch_with(
    evaluator: &DesignEvaluator,
    keys: &[String],
    rows: &[Vec<String>],
    kinds: &[SuspensionKind],
    progress: &dyn Progress,
) -> Vec<BatchRow> {
    rows.par_iter()
        .map(|values| {
            let result = batch_row(evaluator, keys, values, kinds);
            progress.advance(1);
            result
        })
        .collect()
}

fn batch_row(
    evaluator: &DesignEvaluator,
    keys: &[String],
    values: &[String],
    kinds: &[SuspensionKind],
) -> BatchRow {
    if values.len() != keys.len() {
        return Err(StudyError::Input(format!(
            "expected {} fields, found {}",
            keys.len(),
            values.len()
        )));
    }
    let config = evaluator.config_of_text(keys, values)?;
    // One evaluator for every suspension of the row (a row with its own road builds it once).
    let road = evaluator.evaluator_for(&config)?;
    kinds
        .iter()
        .map(|&kind| Ok((kind, evaluate_on(&road, &config, kind)?)))
        .collect()
}

/// Checks the columns of a batch: known keys, each at most once (the whole batch would fail
/// the same way otherwise).
pub fn check_columns(base: &Config, keys: &[String]) -> Result<(), StudyError> {
    if ["road.class", "road.roughness"]
        .iter()
        .all(|k| keys.iter().any(|c| c == k))
    {
        // As in a TOML file and a targets file: the class sets the roughness.
        return Err(StudyError::Input(
            "columns road.class and road.roughness are alternatives: give one of them".into(),
        ));
    }
    let mut probe = base.clone();
    for (i, key) in keys.iter().enumerate() {
        if keys[..i].contains(key) {
            return Err(StudyError::Input(format!("column '{key}' is given twice")));
        }
        if let Err(e) = probe.set(key, &probe_value(base, key)) {
            return Err(StudyError::Input(format!("column '{key}': {e}")));
        }
    }
    Ok(())
}

/// A valid value for a column's key, used to check the header before reading rows.
fn probe_value(base: &Config, key: &str) -> String {
    match key {
        hiirs_config::ROAD_CLASS_KEY => "C".into(),
        hiirs_config::ARB_GEOMETRY_KEY => "physical".into(),
        hiirs_config::MODEL_KEY => "linear".into(),
        _ => base
            .get(key)
            .map(|v| v.to_string())
            .unwrap_or_else(|_| "0".into()),
    }
}

/// The column of a mixed batch that names each row's suspension (`ts`, `arb`, `hiirs`).
pub const SUSPENSION_COLUMN: &str = "suspension";

/// The result of one row of a mixed batch: its suspension and indices.
pub type KindRow = Result<(SuspensionKind, Indices), StudyError>;

/// Evaluates a batch whose [`SUSPENSION_COLUMN`] names each row's suspension and whose
/// other columns are config keys: the rows of each suspension go through [`evaluate_batch`]
/// together; the results come back in the rows' order. An empty cell leaves its key as the
/// base has it, and a value of a key that does not act on the row's suspension fails the
/// row. A missing suspension column or an unknown key fails the batch; a bad row fails only
/// its row.
pub fn evaluate_kinds_batch(
    base: &Config,
    header: &[String],
    rows: &[Vec<String>],
    progress: &dyn Progress,
) -> Result<Vec<KindRow>, StudyError> {
    let Some(column) = header.iter().position(|h| h == SUSPENSION_COLUMN) else {
        return Err(StudyError::Input(format!(
            "the header needs a '{SUSPENSION_COLUMN}' column ({} per row)",
            SuspensionKind::names_listed()
        )));
    };
    let keys: Vec<String> = without(header, column);
    check_columns(base, &keys)?;
    let mut results: Vec<Option<KindRow>> = vec![None; rows.len()];
    let mut groups: Vec<(SuspensionKind, Vec<usize>)> = Vec::new();
    for (n, row) in rows.iter().enumerate() {
        let Some(name) = row.get(column) else {
            results[n] = Some(Err(StudyError::Input(format!(
                "expected {} fields, found {}",
                header.len(),
                row.len()
            ))));
            continue;
        };
        let kind = match name.parse::<SuspensionKind>() {
            Ok(kind) => kind,
            Err(e) => {
                let e = StudyError::from(e).context(&format!("column '{SUSPENSION_COLUMN}'"));
                results[n] = Some(Err(e));
                continue;
            }
        };
        if let Err(e) = check_row_keys(&keys, &without(row, column), kind) {
            results[n] = Some(Err(e));
            continue;
        }
        match groups.iter_mut().find(|(k, _)| *k == kind) {
            Some((_, members)) => members.push(n),
            None => groups.push((kind, vec![n])),
        }
    }
    for (kind, members) in groups {
        let values: Vec<Vec<String>> = members
            .iter()
            .map(|&n| unset_blanks(base, &keys, without(&rows[n], column)))
            .collect();
        let evaluated = evaluate_batch(base, &keys, &values, &[kind], progress)?;
        for (n, row) in members.into_iter().zip(evaluated) {
            results[n] = Some(row.map(|mut r| r.remove(0)));
        }
    }
    Ok(results
        .into_iter()
        .map(|r| r.expect("every row is evaluated or failed"))
        .collect())
}

/// Refuses a value of a key that does not act on the row's suspension (a `hiirs.*` value
/// on a `ts` row would be silently unused); an empty cell leaves such a key unset.
fn check_row_keys(
    keys: &[String],
    values: &[String],
    kind: SuspensionKind,
) -> Result<(), StudyError> {
    for (key, value) in keys.iter().zip(values) {
        if !value.is_empty() && !crate::variable::acts_on(key, kind) {
            return Err(StudyError::Input(format!(
                "column '{key}' = {}: {key} does not act on the {} model; leave the cell \
                 empty on a {} row",
                hiirs_config::shorten(value),
                kind.label(),
                kind.name()
            )));
        }
    }
    Ok(())
}

/// `values` with every empty cell replaced by the base's value: an empty cell leaves its
/// key as the configuration has it.
fn unset_blanks(base: &Config, keys: &[String], mut values: Vec<String>) -> Vec<String> {
    for (key, value) in keys.iter().zip(values.iter_mut()) {
        if value.is_empty() {
            *value = probe_value(base, key);
        }
    }
    values
}

/// `items` without the one at `index`.
fn without(items: &[String], index: usize) -> Vec<String> {
    items
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != index)
        .map(|(_, v)| v.clone())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Silent;

    /// A design that varies a road key but keeps the base's value shares the base road's
    /// evaluator; another value gets its own, and both give the single evaluation's numbers.
    #[test]
    fn rows_on_the_base_road_share_its_evaluator() {
        let base = Config::default();
        let keys = vec!["road.speed".to_string()];
        let designs = DesignEvaluator::new(&base, &keys).unwrap();
        let kind = SuspensionKind::Hiirs;
        for (speed, shared) in [(base.road.speed_kmh, true), (60.0, false)] {
            let config = designs.config_of(&[(keys[0].clone(), speed)]).unwrap();
            assert_eq!(designs.same_road(&config), shared, "{speed} km/h");
            let borrowed = matches!(designs.evaluator_for(&config).unwrap(), Cow::Borrowed(_));
            assert_eq!(borrowed, shared);
            let got = designs.evaluate(&config, kind).unwrap();
            assert_eq!(got, evaluate(&config, kind).unwrap(), "{speed} km/h");
        }
        // The same through a text batch of every suspension.
        let rows = vec![vec!["36".to_string()], vec!["60".to_string()]];
        let batch = evaluate_batch(&base, &keys, &rows, &SuspensionKind::ALL, &Silent).unwrap();
        for (row, speed) in batch.iter().zip([36.0, 60.0]) {
            let mut config = base.clone();
            config.set_value("road.speed", speed).unwrap();
            for (kind, indices) in row.as_ref().unwrap() {
                assert_eq!(*indices, evaluate(&config, *kind).unwrap(), "{speed} km/h");
            }
        }
    }
}
