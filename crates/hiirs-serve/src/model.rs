//! A design as the page sends it (a suspension and config values), checked by the config's
//! own rules (those of `--set`), and what the page draws of it: the indices of the three
//! suspensions at its parameters, its response spectra and its strut impedance. The HIIRS is
//! evaluated by the model its config's `hiirs.model` names (the linear impedance chain,
//! docs/model.md §4, or the equivalent-linear rectified circuit, §10), sent by the page as a
//! text value like `road.class`.

use std::collections::BTreeMap;

use hiirs_config::Config;
use hiirs_model::{EquivalentStrut, HiirsModel, HydraulicChain, C64};
use hiirs_spectra::spectra::log_grid;
use hiirs_spectra::{Indices, ResponseSpectra};
use hiirs_study::cornering::CorneringIndices;
use hiirs_study::{design, response, DesignEvaluator, SuspensionKind};
use serde::{Deserialize, Serialize};

use crate::ApiError;

/// Most values one design may carry (the config has fewer keys).
pub const MAX_VALUES: usize = 128;

/// Frequencies of the spectra unless the request asks for another number.
pub const DEFAULT_POINTS: usize = 160;

/// Most frequencies a request may ask for.
pub const MAX_POINTS: usize = 2000;

/// A design as sent by the page: a suspension and config values (numbers, or text as
/// `--set` takes it, e.g. `"road.class": "D"`) over the server's base config.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignRequest {
    /// `ts`, `arb` or `hiirs` (default `hiirs`).
    #[serde(default)]
    pub suspension: Option<String>,
    /// Config key → value.
    #[serde(default)]
    pub values: BTreeMap<String, serde_json::Value>,
}

/// A checked design.
#[derive(Debug, Clone)]
pub struct Design {
    /// Its suspension.
    pub kind: SuspensionKind,
    /// The base config with its values, validated.
    pub config: Config,
}

/// Checks a design: a known suspension, at most [`MAX_VALUES`] values, each a number or
/// text the config's `set` accepts, the whole validated. Errors name the key; `role` (e.g.
/// `"pinned design"`) prefixes the message when the design is not the current one.
pub fn parse_design(
    base: &Config,
    request: &DesignRequest,
    role: Option<&str>,
) -> Result<Design, ApiError> {
    let prefix = |e: ApiError| match role {
        Some(r) => ApiError {
            error: format!("{r}: {}", e.error),
            ..e
        },
        None => e,
    };
    let kind = match &request.suspension {
        None => SuspensionKind::Hiirs,
        Some(name) => name.parse::<SuspensionKind>().map_err(|e| {
            prefix(ApiError::with(
                422,
                Some("suspension".to_string()),
                e.to_string(),
            ))
        })?,
    };
    if request.values.len() > MAX_VALUES {
        return Err(prefix(ApiError::with(
            422,
            Some("values".to_string()),
            format!(
                "{} values: expected at most {MAX_VALUES}",
                request.values.len()
            ),
        )));
    }
    let mut config = base.clone();
    for (key, value) in &request.values {
        let text = match value {
            serde_json::Value::Number(n) => n.to_string(),
            serde_json::Value::String(s) => s.trim().to_string(),
            other => {
                return Err(prefix(ApiError::with(
                    422,
                    Some(key.clone()),
                    format!("{key} = {other}: expected a number or a text value"),
                )))
            }
        };
        config
            .set(key, &text)
            .map_err(|e| prefix(ApiError::config(&e)))?;
    }
    config
        .validate()
        .map_err(|e| prefix(ApiError::config(&e)))?;
    Ok(Design { kind, config })
}

/// Evaluates designs over the base config's road, or over a design's own road when it
/// changes the road, the band or the integration.
#[derive(Debug, Clone)]
pub struct Evaluator {
    shared: DesignEvaluator,
}

/// The model a suspension of a config is evaluated by: `hiirs.model` for the HIIRS, the
/// linear model for TS and ARB (docs/model.md §10).
pub fn model_of(config: &Config, kind: SuspensionKind) -> HiirsModel {
    match kind {
        SuspensionKind::Hiirs => config.hiirs_model,
        SuspensionKind::Ts | SuspensionKind::Arb => HiirsModel::Linear,
    }
}

impl Evaluator {
    /// The evaluator of a validated base config.
    pub fn new(base: &Config) -> Result<Self, hiirs_study::StudyError> {
        Ok(Self {
            shared: DesignEvaluator::new(base, &[])?,
        })
    }

    /// The indices of one suspension of a design's config.
    pub fn indices(&self, config: &Config, kind: SuspensionKind) -> Result<Indices, ApiError> {
        let base = self.shared.base();
        let same_road = config.road == base.road
            && config.band == base.band
            && config.tolerance == base.tolerance;
        if same_road {
            Ok(self.shared.evaluate(config, kind)?)
        } else {
            Ok(design::evaluate(config, kind)?)
        }
    }

    /// The equivalent-linear struts of a config's HIIRS at their fixed point on its road
    /// (docs/model.md §10).
    pub fn equivalent_strut(&self, config: &Config) -> Result<EquivalentStrut, ApiError> {
        let road = self.shared.evaluator_for(config)?;
        let circuit = config.simulation.circuit();
        let (strut, _) = road
            .equivalent_strut(&config.vehicle, &config.hiirs, &circuit)
            .map_err(hiirs_study::StudyError::from)?;
        Ok(strut)
    }
}

/// The indices of one suspension, as the documented JSON.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct IndicesJson(#[serde(with = "hiirs_study::indices_json")] pub Indices);

/// The strut seen from the car: `|z|` of its mechanical impedance F/v and its real part (the
/// effective damping), N·s/m, per frequency (docs/model.md §4 for the linear HIIRS; a damper
/// `C_e` for TS and ARB, whose bar acts on roll only). The equivalent-linear HIIRS (§10) has
/// one impedance per mode, its struts sharing the motor: `magnitude` and `damping` are those
/// of the bounce (in-phase) mode and `roll_magnitude`, `roll_damping` those of the roll
/// (anti-phase) mode.
#[derive(Debug, Clone, Serialize)]
pub struct Impedance {
    /// Frequencies, Hz.
    pub frequency: Vec<f64>,
    /// `|z|`, N·s/m.
    pub magnitude: Vec<f64>,
    /// `Re z`, N·s/m.
    pub damping: Vec<f64>,
    /// `|z|` of the roll mode when it differs from the bounce mode's, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_magnitude: Option<Vec<f64>>,
    /// `Re z` of the roll mode when it differs from the bounce mode's, N·s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_damping: Option<Vec<f64>>,
}

/// Everything the page draws of one design.
#[derive(Debug, Clone, Serialize)]
pub struct DesignResult {
    /// The design's suspension.
    pub suspension: SuspensionKind,
    /// The model the design's suspension was evaluated by (`linear` for TS and ARB; the
    /// HIIRS's indices of `indices` are those of `hiirs.model` whatever the suspension).
    pub model: HiirsModel,
    /// Fixed-point iterations of the equivalent-linear model (0 for the linear model).
    pub model_iterations: usize,
    /// The indices of TS, ARB and HIIRS at the design's parameters, by suspension name.
    pub indices: BTreeMap<&'static str, IndicesJson>,
    /// Response spectra of the design's suspension.
    pub spectra: ResponseSpectra,
    /// Its strut impedance.
    pub impedance: Impedance,
    /// Its step steer and sine steer (docs/model.md §11).
    pub cornering: CorneringCurves,
}

/// What the cornering panel draws: the figures, the step steer's roll over time and the
/// sine steer's roll gain over frequency.
#[derive(Debug, Clone, Serialize)]
pub struct CorneringCurves {
    /// Roll gradient, the step steer's figures and the sine steer's peak.
    pub figures: CorneringIndices,
    /// Time from the start of the step, s (at most [`CORNERING_POINTS`] samples).
    pub time: Vec<f64>,
    /// Roll angle, deg.
    pub roll: Vec<f64>,
    /// Sine steer frequencies, Hz.
    pub frequency: Vec<f64>,
    /// Roll angle per lateral acceleration, deg/g.
    pub gain: Vec<f64>,
}

/// Most samples of the step steer's roll sent to the page.
pub const CORNERING_POINTS: usize = 400;

/// The cornering curves of a design's suspension under its model.
pub fn cornering(design: &Design) -> Result<CorneringCurves, ApiError> {
    let record = hiirs_study::cornering::cornering_record(&design.config, design.kind)?;
    let h = &record.step.history;
    let every = h.roll.len().div_ceil(CORNERING_POINTS).max(1);
    let (time, roll) = h
        .roll
        .iter()
        .enumerate()
        .step_by(every)
        .map(|(k, r)| (k as f64 * h.interval, r.to_degrees()))
        .unzip();
    Ok(CorneringCurves {
        figures: record.indices,
        time,
        roll,
        frequency: record.sine.frequency,
        gain: record.sine.gain,
    })
}

/// Computes what the page draws of a design over `points` frequencies of its band.
pub fn compute(
    evaluator: &Evaluator,
    design: &Design,
    points: usize,
) -> Result<DesignResult, ApiError> {
    let mut indices = BTreeMap::new();
    for kind in SuspensionKind::ALL {
        indices.insert(
            kind.name(),
            IndicesJson(evaluator.indices(&design.config, kind)?),
        );
    }
    let named = [("design".to_string(), design.config.clone(), design.kind)];
    let spectra = response::run(&named, points)?
        .pop()
        .map(|(_, s)| s)
        .ok_or_else(|| ApiError::with(500, None, "no spectra computed"))?;
    let model = model_of(&design.config, design.kind);
    let impedance = match model {
        HiirsModel::Equivalent => equivalent_impedance(
            &evaluator.equivalent_strut(&design.config)?,
            &spectra.frequency,
        ),
        HiirsModel::Linear => impedance(&design.config, design.kind, &spectra.frequency)?,
    };
    Ok(DesignResult {
        suspension: design.kind,
        model,
        model_iterations: indices[design.kind.name()].0.model_iterations,
        indices,
        spectra,
        impedance,
        cornering: cornering(design)?,
    })
}

/// The strut impedance of a suspension on a frequency grid.
pub fn impedance(
    config: &Config,
    kind: SuspensionKind,
    frequency: &[f64],
) -> Result<Impedance, ApiError> {
    let (magnitude, damping) = match kind {
        SuspensionKind::Hiirs => {
            let chain = HydraulicChain::new(&config.hiirs)
                .map_err(|e| ApiError::with(422, None, e.to_string()))?;
            let mut magnitude = Vec::with_capacity(frequency.len());
            let mut damping = Vec::with_capacity(frequency.len());
            for f in frequency {
                let z = chain
                    .strut(2.0 * std::f64::consts::PI * f)
                    .map_err(|e| ApiError::with(500, None, format!("numerical failure: {e}")))?
                    .impedance;
                magnitude.push(z.norm());
                damping.push(z.re);
            }
            (magnitude, damping)
        }
        SuspensionKind::Ts | SuspensionKind::Arb => {
            let c = config.traditional.damping;
            (vec![c; frequency.len()], vec![c; frequency.len()])
        }
    };
    Ok(Impedance {
        frequency: frequency.to_vec(),
        magnitude,
        damping,
        roll_magnitude: None,
        roll_damping: None,
    })
}

/// The modal impedances of the equivalent-linear struts on a frequency grid
/// ([`EquivalentStrut::response`]).
pub fn equivalent_impedance(strut: &EquivalentStrut, frequency: &[f64]) -> Impedance {
    let modes: Vec<[C64; 2]> = frequency
        .iter()
        .map(|f| strut.response(2.0 * std::f64::consts::PI * f).0)
        .collect();
    let part = |m: usize, g: fn(&C64) -> f64| modes.iter().map(|z| g(&z[m])).collect::<Vec<_>>();
    Impedance {
        frequency: frequency.to_vec(),
        magnitude: part(0, |z| z.norm()),
        damping: part(0, |z| z.re),
        roll_magnitude: Some(part(1, |z| z.norm())),
        roll_damping: Some(part(1, |z| z.re)),
    }
}

/// The frequency grid of a config (as [`response::run`] makes it), for tests.
pub fn grid(config: &Config, points: usize) -> Vec<f64> {
    log_grid(config.band.f_min, config.band.f_max, points)
}
