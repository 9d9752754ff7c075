//! The configuration value and its parsing.

use std::collections::BTreeMap;
use std::path::Path;

use hiirs_model::{
    AntiRollBarParams, BarGeometry, CorneringParams, HalfCar, HiirsModel, HiirsParams, ModelError,
    Suspension, SuspensionKind, TraditionalParams, VehicleParams,
};
use hiirs_spectra::evaluate::DEFAULT_TOLERANCE;
use hiirs_spectra::{Band, Evaluator, RoadClass, RoadParams, SpectraError};
use serde::Serialize;

use crate::error::one_line;
use crate::keys::{
    key_spec, keys, suggest, ARB_GEOMETRY_EXPECTED, ARB_GEOMETRY_KEY, MODEL_EXPECTED, MODEL_KEY,
    ROAD_CLASS_KEY,
};
use crate::ConfigError;

/// A complete configuration: the parameters of every model, the road and the integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The mechanical half-car.
    pub vehicle: VehicleParams,
    /// The road (its `roughness` follows `road_class` when that is set).
    pub road: RoadParams,
    /// The ISO 8608 class, when the road was given by class.
    pub road_class: Option<RoadClass>,
    /// The frequency band of every index.
    pub band: Band,
    /// The dampers of TS and ARB.
    pub traditional: TraditionalParams,
    /// The anti-roll bar.
    pub anti_roll_bar: AntiRollBarParams,
    /// The HIIRS hydraulics.
    pub hiirs: HiirsParams,
    /// Relative tolerance of the frequency integration.
    pub tolerance: f64,
    /// The nonlinear time-domain model and its integration (`[simulation]`).
    pub simulation: hiirs_sim::NonlinearParams,
    /// The controlled generator load of the nonlinear model (`[control]`).
    pub control: hiirs_sim::ControlParams,
    /// The frequency-domain model of the HIIRS (`hiirs.model`).
    pub hiirs_model: HiirsModel,
    /// The cornering manoeuvre (`[cornering]`, docs/model.md §11).
    pub cornering: CorneringParams,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            vehicle: VehicleParams::default(),
            road: RoadParams::default(),
            road_class: None,
            band: Band::default(),
            traditional: TraditionalParams::default(),
            anti_roll_bar: AntiRollBarParams::default(),
            hiirs: HiirsParams::default(),
            tolerance: DEFAULT_TOLERANCE,
            simulation: hiirs_sim::NonlinearParams::default(),
            control: hiirs_sim::ControlParams::default(),
            hiirs_model: HiirsModel::Linear,
            cornering: CorneringParams::default(),
        }
    }
}

/// A parameter value in outputs: a number, or the road class letter.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A numeric key.
    Number(f64),
    /// `road.class`.
    Text(String),
}

/// Largest configuration file read, bytes (1 MiB): every key with a long comment takes
/// some 20 KiB, so a larger file is not a configuration (a device, a log, a mistake).
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

impl Config {
    /// Reads a TOML file of at most [`MAX_CONFIG_BYTES`]. Errors name the file.
    pub fn load(path: &Path) -> Result<Config, ConfigError> {
        let text = hiirs_files::read_bounded(path, MAX_CONFIG_BYTES, "the configuration")
            .map_err(|e| ConfigError::Other(e.to_string()))?;
        Config::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses TOML text (`origin` names it in errors) on top of the defaults, and validates.
    /// Keys that set both sides (`vehicle.unsprung_mass`) apply before per-side ones
    /// (`vehicle.left.unsprung_mass`) whatever their order in the file.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Config, ConfigError> {
        let table: toml::Table = toml::from_str(text).map_err(|e| ConfigError::Malformed {
            path: origin.to_string(),
            reason: one_line(&e.to_string()),
        })?;
        let mut flat = Vec::new();
        flatten_toml("", &table, &mut flat);
        let prefix = format!("{origin}: ");
        let mut config = Config::default();
        let has = |k: &str| flat.iter().any(|(key, _)| key == k);
        if has(ROAD_CLASS_KEY) && has("road.roughness") {
            return Err(ConfigError::Other(format!(
                "{prefix}road.class and road.roughness are alternatives: give one of them"
            )));
        }
        // Shared keys first, then per-side overrides.
        flat.sort_by_key(|(k, _)| key_spec(k).is_some_and(|s| s.side_override));
        for (key, value) in &flat {
            match value {
                toml::Value::Integer(i) => config.set_number(key, *i as f64, &prefix)?,
                toml::Value::Float(x) => config.set_number(key, *x, &prefix)?,
                toml::Value::String(s) if key == ROAD_CLASS_KEY => config.set_class(s, &prefix)?,
                toml::Value::String(s) if key == ARB_GEOMETRY_KEY => {
                    config.set_geometry(s, &prefix)?
                }
                toml::Value::String(s) if key == MODEL_KEY => config.set_model(s, &prefix)?,
                other => {
                    config.check_key(key, &prefix)?;
                    let expected = match key.as_str() {
                        ROAD_CLASS_KEY => "a road class \"A\" to \"H\"",
                        ARB_GEOMETRY_KEY => ARB_GEOMETRY_EXPECTED,
                        MODEL_KEY => MODEL_EXPECTED,
                        _ => "a number",
                    };
                    return Err(ConfigError::InvalidValue {
                        key: key.clone(),
                        value: other.to_string(),
                        expected: expected.into(),
                        origin: prefix,
                    });
                }
            }
        }
        config.validate_with(&prefix)?;
        Ok(config)
    }

    /// Applies one `key=value` override (as given to `--set`) and validates the result.
    pub fn apply_override(&mut self, assignment: &str) -> Result<(), ConfigError> {
        self.apply_overrides(&[assignment])
    }

    /// Applies `key=value` overrides in order, then validates the result once, so that
    /// keys checked against each other may come in any order (`road.speed=20` before the
    /// `road.f_max` its tyre envelope allows, §2).
    pub fn apply_overrides<S: AsRef<str>>(&mut self, assignments: &[S]) -> Result<(), ConfigError> {
        for assignment in assignments {
            let assignment = assignment.as_ref();
            let (key, value) = assignment.split_once('=').ok_or_else(|| {
                ConfigError::Other(format!(
                    "--set {}: expected key=value, e.g. hiirs.cylinder_bore=0.04",
                    crate::shorten(assignment)
                ))
            })?;
            self.set(key.trim(), value.trim())?;
        }
        self.validate()
    }

    /// Sets a key from text, without the cross-key validation of [`Config::validate`].
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        if key == ROAD_CLASS_KEY {
            return self.set_class(value, "");
        }
        if key == ARB_GEOMETRY_KEY {
            return self.set_geometry(value, "");
        }
        if key == MODEL_KEY {
            return self.set_model(value, "");
        }
        self.check_key(key, "")?;
        let number: f64 = value.parse().map_err(|_| ConfigError::InvalidValue {
            key: key.into(),
            value: value.into(),
            expected: "a number".into(),
            origin: String::new(),
        })?;
        self.set_number(key, number, "")
    }

    /// Sets a numeric key. Non-finite values are refused here; ranges are checked by
    /// [`Config::validate`].
    pub fn set_value(&mut self, key: &str, value: f64) -> Result<(), ConfigError> {
        self.set_number(key, value, "")
    }

    /// Reads a numeric key.
    /// A text key (`road.class`, `anti_roll_bar.geometry`, `hiirs.model`) has no number:
    /// asking for one is an error naming it, as an unknown key is.
    pub fn get(&self, key: &str) -> Result<f64, ConfigError> {
        self.check_key(key, "")?;
        match key_spec(key) {
            Some(spec) => Ok((spec.get)(self)),
            None => Err(ConfigError::Other(format!(
                "{key} is a text key: it has no numeric value"
            ))),
        }
    }

    fn check_key(&self, key: &str, origin: &str) -> Result<(), ConfigError> {
        if [ROAD_CLASS_KEY, ARB_GEOMETRY_KEY, MODEL_KEY].contains(&key) || key_spec(key).is_some() {
            Ok(())
        } else {
            Err(ConfigError::UnknownKey {
                key: key.into(),
                suggestion: suggest(key).map(String::from),
                origin: origin.into(),
            })
        }
    }

    fn set_number(&mut self, key: &str, value: f64, origin: &str) -> Result<(), ConfigError> {
        if [ROAD_CLASS_KEY, ARB_GEOMETRY_KEY, MODEL_KEY].contains(&key) {
            let expected = match key {
                ROAD_CLASS_KEY => "a road class \"A\" to \"H\"",
                ARB_GEOMETRY_KEY => ARB_GEOMETRY_EXPECTED,
                _ => MODEL_EXPECTED,
            };
            return Err(ConfigError::InvalidValue {
                key: key.into(),
                value: crate::echo_number(value),
                expected: expected.into(),
                origin: origin.into(),
            });
        }
        self.check_key(key, origin)?;
        if !value.is_finite() {
            return Err(ConfigError::InvalidValue {
                key: key.into(),
                value: crate::echo_number(value),
                expected: "a finite number".into(),
                origin: origin.into(),
            });
        }
        (key_spec(key).expect("checked").set)(self, value);
        match key {
            "road.roughness" => self.road_class = None,
            "road.waviness" => self.sync_class_roughness(),
            _ => {}
        }
        Ok(())
    }

    fn set_class(&mut self, value: &str, origin: &str) -> Result<(), ConfigError> {
        let class = RoadClass::parse(value).ok_or_else(|| ConfigError::InvalidValue {
            key: ROAD_CLASS_KEY.into(),
            value: value.into(),
            expected: "a road class A to H".into(),
            origin: origin.into(),
        })?;
        self.road_class = Some(class);
        self.sync_class_roughness();
        Ok(())
    }

    fn set_geometry(&mut self, value: &str, origin: &str) -> Result<(), ConfigError> {
        self.anti_roll_bar.geometry =
            BarGeometry::parse(value).ok_or_else(|| ConfigError::InvalidValue {
                key: ARB_GEOMETRY_KEY.into(),
                value: value.into(),
                expected: ARB_GEOMETRY_EXPECTED.into(),
                origin: origin.into(),
            })?;
        Ok(())
    }

    fn set_model(&mut self, value: &str, origin: &str) -> Result<(), ConfigError> {
        self.hiirs_model = HiirsModel::parse(value).ok_or_else(|| ConfigError::InvalidValue {
            key: MODEL_KEY.into(),
            value: value.into(),
            expected: MODEL_EXPECTED.into(),
            origin: origin.into(),
        })?;
        Ok(())
    }

    fn sync_class_roughness(&mut self) {
        if let Some(class) = self.road_class {
            self.road.roughness = class.roughness(self.road.waviness);
        }
    }

    /// Checks every parameter's range and the cross-key conditions.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_with("")
    }

    fn validate_with(&self, origin: &str) -> Result<(), ConfigError> {
        let symmetric = self.vehicle.is_symmetric();
        let model = |e: ModelError| self.model_error(e, origin, symmetric);
        self.vehicle.validate().map_err(model)?;
        for kind in SuspensionKind::ALL {
            self.suspension(kind).validate().map_err(model)?;
        }
        self.cornering.validate().map_err(model)?;
        self.road
            .validate()
            .map_err(|e| self.spectra_error(e, origin))?;
        if self.band.f_min.is_finite()
            && self.band.f_max.is_finite()
            && self.band.f_min >= self.band.f_max
        {
            // Either key may be the wrong one: name both.
            return Err(ConfigError::Other(format!(
                "{origin}road.f_min = {} must be below road.f_max = {}",
                crate::echo_number(self.band.f_min),
                crate::echo_number(self.band.f_max)
            )));
        }
        self.band
            .validate_on(&self.road)
            .map_err(|e| self.spectra_error(e, origin))?;
        if !(self.tolerance > 1e-14 && self.tolerance <= 1e-2) {
            return Err(ConfigError::InvalidValue {
                key: "integration.tolerance".into(),
                value: crate::echo_number(self.tolerance),
                expected: "a relative tolerance in (1e-14, 1e-2]".into(),
                origin: origin.into(),
            });
        }
        if let Err(hiirs_sim::SimError::InvalidParameter {
            name,
            value,
            expected,
        }) = self
            .simulation
            .validate()
            .and_then(|()| self.control.validate())
        {
            return Err(ConfigError::InvalidValue {
                key: name.into(),
                value: crate::echo_number(value),
                expected: expected.into(),
                origin: origin.into(),
            });
        }
        Ok(())
    }

    /// Checks a design range `[lower, upper]` of `key` on this configuration: finite,
    /// `lower < upper`, and both ends admissible (the configuration validates with either).
    /// Every admissible set is an interval, so the whole range is then admissible.
    ///
    /// This is the one rule for the bounds of a design variable in every command; for
    /// example `hiirs.rod_diameter_ratio` admits `[0, 1)` (a rod as wide as the bore leaves
    /// no annulus), so an upper bound of 1 is refused whichever command is given it.
    pub fn check_range(&self, key: &str, lower: f64, upper: f64) -> Result<(), ConfigError> {
        self.check_key(key, "")?;
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(ConfigError::Other(format!(
                "bounds of {}: [{}, {}] must be finite with lower < upper",
                crate::shorten(key),
                crate::echo_number(lower),
                crate::echo_number(upper)
            )));
        }
        for end in [lower, upper] {
            let mut probe = self.clone();
            probe.set_number(key, end, "")?;
            probe.validate().map_err(|e| {
                ConfigError::Other(format!(
                    "bounds of {key}: [{}, {}] leave the admissible values ({e})",
                    crate::echo_number(lower),
                    crate::echo_number(upper)
                ))
            })?;
        }
        Ok(())
    }

    fn model_error(&self, e: ModelError, origin: &str, symmetric: bool) -> ConfigError {
        match e {
            ModelError::InvalidParameter {
                name,
                value,
                expected,
            } => {
                // A symmetric car was set through the shared key: name that one.
                let key = match name.strip_prefix("vehicle.left.") {
                    Some(field) if symmetric => format!("vehicle.{field}"),
                    _ => name.to_string(),
                };
                ConfigError::InvalidValue {
                    key,
                    value: crate::echo_number(value),
                    expected: expected.into(),
                    origin: origin.into(),
                }
            }
            other => ConfigError::Other(format!("{origin}{other}")),
        }
    }

    fn spectra_error(&self, e: SpectraError, origin: &str) -> ConfigError {
        match e {
            SpectraError::InvalidParameter {
                name,
                value,
                expected,
            } => ConfigError::InvalidValue {
                key: name.into(),
                value: crate::echo_number(value),
                expected: expected.into(),
                origin: origin.into(),
            },
            SpectraError::AboveTyreEnvelope {
                f_max,
                limit,
                speed_kmh,
            } => ConfigError::InvalidValue {
                key: "road.f_max".into(),
                value: crate::echo_number(f_max),
                expected: format!(
                    "at most {} Hz: a tyre envelopes road wavelengths below 0.1 m, so the band \
                     ends at 10 cycles/m (ISO 8608:2016) times road.speed = {} km/h; \
                     lower road.f_max or raise road.speed",
                    rounded(limit),
                    crate::echo_number(speed_kmh)
                ),
                origin: origin.into(),
            },
            other => ConfigError::Other(format!("{origin}{other}")),
        }
    }

    /// The suspension of a kind with this config's parameters (ARB = TS dampers + bar).
    pub fn suspension(&self, kind: SuspensionKind) -> Suspension {
        match kind {
            SuspensionKind::Ts => Suspension::Traditional(self.traditional),
            SuspensionKind::Arb => Suspension::AntiRollBar(self.traditional, self.anti_roll_bar),
            SuspensionKind::Hiirs => Suspension::Hiirs(self.hiirs),
        }
    }

    /// The half-car of a kind.
    pub fn half_car(&self, kind: SuspensionKind) -> Result<HalfCar, ConfigError> {
        HalfCar::new(self.vehicle, self.suspension(kind))
            .map_err(|e| self.model_error(e, "", self.vehicle.is_symmetric()))
    }

    /// The evaluator for this road, band and tolerance.
    pub fn evaluator(&self) -> Result<Evaluator, ConfigError> {
        Evaluator::new(self.road, self.band, self.tolerance).map_err(|e| self.spectra_error(e, ""))
    }

    /// Every key with the value in use, for outputs. Per-side keys appear only where the
    /// two sides differ (and then replace the shared key); `road.class` when it is set.
    pub fn values(&self) -> BTreeMap<String, ParamValue> {
        let mut out = BTreeMap::new();
        for spec in keys() {
            let shared_twin = spec.key.strip_prefix("vehicle.").and_then(|rest| {
                let field = rest.strip_prefix("left.").or(rest.strip_prefix("right."))?;
                Some(format!("vehicle.{field}"))
            });
            let differs = |field_key: &str| {
                let l = key_spec(&field_key.replacen("vehicle.", "vehicle.left.", 1))
                    .map(|s| (s.get)(self));
                let r = key_spec(&field_key.replacen("vehicle.", "vehicle.right.", 1))
                    .map(|s| (s.get)(self));
                l.is_some() && l != r
            };
            let show = match &shared_twin {
                Some(shared) => differs(shared),
                None => !differs(spec.key),
            };
            if show {
                out.insert(spec.key.to_string(), ParamValue::Number((spec.get)(self)));
            }
        }
        out.insert(
            ARB_GEOMETRY_KEY.to_string(),
            ParamValue::Text(self.anti_roll_bar.geometry.name().to_string()),
        );
        out.insert(
            MODEL_KEY.to_string(),
            ParamValue::Text(self.hiirs_model.name().to_string()),
        );
        if let Some(class) = self.road_class {
            out.insert(
                ROAD_CLASS_KEY.to_string(),
                ParamValue::Text(class.letter().to_string()),
            );
        }
        out
    }
}

/// A frequency limit for a message: three decimals at most, no trailing zeros.
fn rounded(x: f64) -> String {
    let text = format!("{x:.3}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Flattens nested TOML tables into dotted keys (`prefix.` before each, when not empty),
/// appended to `out` in table order.
pub fn flatten_toml(prefix: &str, table: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => flatten_toml(&key, t, out),
            other => out.push((key, other.clone())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_every_default_toml_key_parses_back() {
        let c = Config::from_toml_str(&crate::default_toml(), "defaults").unwrap();
        assert_eq!(c, Config::default());
    }

    #[test]
    fn road_class_sets_roughness_and_follows_waviness() {
        let mut c = Config::default();
        c.apply_override("road.class=D").unwrap();
        assert!((c.road.roughness - 1024e-6 * 0.01).abs() < 1e-15);
        c.apply_override("road.waviness=1.25").unwrap();
        assert!((c.road.roughness - 1024e-6 * 0.1f64.powf(2.5)).abs() < 1e-15);
        c.apply_override("road.roughness=1e-6").unwrap();
        assert_eq!(c.road_class, None);
        let e = Config::from_toml_str("[road]\nclass = \"C\"\nroughness = 1e-6\n", "f.toml")
            .unwrap_err();
        assert!(e.to_string().contains("alternatives"));
    }

    #[test]
    fn bad_inputs_are_one_line_errors_naming_the_key() {
        let cases = [
            ("vehicle.sprung_mass=0", "vehicle.sprung_mass"),
            ("vehicle.unsprung_mass=-3", "vehicle.unsprung_mass"),
            ("hiirs.rod_diameter_ratio=1", "hiirs.rod_diameter_ratio"),
            ("road.f_min=0", "road.f_min"),
            ("road.f_min=90", "road.f_max"),
            ("road.f_max=1e9", "road.f_max"),
            ("road.waviness=2", "road.waviness"),
            ("hiirs.bulk_modulus=nan", "hiirs.bulk_modulus"),
            ("hiirs.bulk_modulus=inf", "hiirs.bulk_modulus"),
            ("hiirs.cylinder_bore=abc", "hiirs.cylinder_bore"),
            ("hiirs.cylinder_bor=0.04", "hiirs.cylinder_bore"),
            ("road.class=Q", "road.class"),
            ("anti_roll_bar.geometry=bent", "anti_roll_bar.geometry"),
            ("simulation.air_fraction=-0.1", "simulation.air_fraction"),
            (
                "simulation.vapour_pressure=2e5",
                "simulation.atmospheric_pressure",
            ),
            (
                "vehicle.left.strut_distance=-1",
                "vehicle.left.strut_distance",
            ),
        ];
        for (assignment, key) in cases {
            let mut c = Config::default();
            let e = c.apply_override(assignment).unwrap_err().to_string();
            assert!(e.contains(key), "{assignment}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
        assert!(Config::default().apply_override("no-equals").is_err());
    }

    #[test]
    fn bar_geometry_is_a_text_key() {
        let mut c = Config::default();
        assert_eq!(c.anti_roll_bar.geometry, BarGeometry::Paper);
        c.apply_override("anti_roll_bar.geometry=physical").unwrap();
        assert_eq!(c.anti_roll_bar.geometry, BarGeometry::Physical);
        let t =
            Config::from_toml_str("[anti_roll_bar]\ngeometry = \"physical\"\n", "g.toml").unwrap();
        assert_eq!(t, c);
        let e = Config::from_toml_str("[anti_roll_bar]\ngeometry = 1\n", "g.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("anti_roll_bar.geometry") && e.contains("physical"),
            "{e}"
        );
        assert_eq!(
            c.values()["anti_roll_bar.geometry"],
            ParamValue::Text("physical".into())
        );
    }

    #[test]
    fn toml_errors_name_the_file_and_key() {
        let e = Config::from_toml_str("[hiirs]\ncylinder_bore = \"big\"\n", "my.toml").unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("my.toml") && text.contains("hiirs.cylinder_bore"),
            "{text}"
        );
        let e = Config::from_toml_str("[hiirs\n", "broken.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("broken.toml") && !e.contains('\n'), "{e}");
        let e = Config::from_toml_str("[hiirs]\nbore = 1\n", "k.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown key 'hiirs.bore'"), "{e}");
        let e = Config::load(Path::new("/nonexistent/x.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/x.toml"), "{e}");
    }

    #[test]
    fn per_side_keys_override_the_shared_one_whatever_the_order() {
        let text = "[vehicle.left]\nunsprung_mass = 110\n[vehicle]\nunsprung_mass = 100\n";
        let c = Config::from_toml_str(text, "t").unwrap();
        assert_eq!(c.vehicle.left.unsprung_mass, 110.0);
        assert_eq!(c.vehicle.right.unsprung_mass, 100.0);
        let values = c.values();
        assert!(values.contains_key("vehicle.left.unsprung_mass"));
        assert!(!values.contains_key("vehicle.unsprung_mass"));
        assert!(Config::default()
            .values()
            .contains_key("vehicle.unsprung_mass"));
    }
}
