//! The JSON of a sensitivity run and of its raw design.

use std::collections::BTreeMap;

use hiirs_model::SuspensionKind;

use super::{ranks, scale_name, Analysis, EmptyAccumulators, Method, MorrisRow, SensitivityReport};
use crate::StudyError;

#[derive(serde::Serialize)]
struct MorrisJson {
    mu_star: Vec<f64>,
    sigma: Vec<f64>,
    share: Vec<f64>,
    mu: Vec<f64>,
    mu_star_conf: Vec<f64>,
    rank: Vec<usize>,
    cumulative_share: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paper_share: Option<Vec<f64>>,
}

#[derive(serde::Serialize)]
struct SobolJson<'a> {
    s1: &'a [f64],
    s1_conf: &'a [f64],
    st: &'a [f64],
    st_conf: &'a [f64],
    rank: Vec<usize>,
}

#[derive(serde::Serialize)]
#[serde(untagged)]
enum ResultJson<'a> {
    Morris(MorrisJson),
    Sobol(SobolJson<'a>),
}

impl SensitivityReport {
    fn result_json(&self, o: usize) -> ResultJson<'_> {
        match &self.analysis {
            Analysis::Morris { .. } => {
                let rows = self.morris_rows(o).expect("morris");
                let column = |f: fn(&MorrisRow) -> f64| rows.iter().map(f).collect::<Vec<_>>();
                ResultJson::Morris(MorrisJson {
                    mu_star: column(|r| r.mu_star),
                    sigma: column(|r| r.sigma),
                    share: column(|r| r.share),
                    mu: column(|r| r.mu),
                    mu_star_conf: column(|r| r.mu_star_conf),
                    rank: rows.iter().map(|r| r.rank).collect(),
                    cumulative_share: column(|r| r.cumulative_share),
                    paper_share: self.paper_shares(o),
                })
            }
            Analysis::Sobol { analysis, .. } => {
                let idx = &analysis.outputs[o];
                ResultJson::Sobol(SobolJson {
                    s1: &idx.first_order,
                    s1_conf: &idx.first_order_conf,
                    st: &idx.total_order,
                    st_conf: &idx.total_order_conf,
                    rank: ranks(&idx.total_order),
                })
            }
        }
    }
}

/// The JSON of a sensitivity run (`hiirs sensitivity --json`, `<method>.json`): `method`,
/// `seed`, `parameters`, `bounds`, `scale`, `suspension`, `evaluations`, `results` (per
/// objective; arrays in the order of `parameters`) and the method's settings
/// (`trajectories`, `levels`, `pool` or `samples`), the `model` that evaluated the designs, and for the HIIRS `empty_accumulators`
/// (designs with an accumulator pre-charged at or above the system pressure).
impl serde::Serialize for SensitivityReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Json<'a> {
            method: Method,
            seed: u64,
            parameters: Vec<String>,
            bounds: Vec<[f64; 2]>,
            scale: &'static str,
            suspension: SuspensionKind,
            model: hiirs_model::HiirsModel,
            evaluations: usize,
            results: BTreeMap<&'static str, ResultJson<'a>>,
            #[serde(skip_serializing_if = "Option::is_none")]
            trajectories: Option<usize>,
            #[serde(skip_serializing_if = "Option::is_none")]
            levels: Option<usize>,
            #[serde(skip_serializing_if = "Option::is_none")]
            pool: Option<Option<usize>>,
            #[serde(skip_serializing_if = "Option::is_none")]
            samples: Option<usize>,
            #[serde(skip_serializing_if = "Option::is_none")]
            empty_accumulators: Option<EmptyAccumulators>,
        }
        let st = &self.settings;
        let morris = st.method == Method::Morris;
        Json {
            method: st.method,
            seed: st.seed,
            parameters: st.keys(),
            bounds: st.parameters.iter().map(|p| [p.lower, p.upper]).collect(),
            scale: scale_name(st.scale),
            suspension: st.suspension,
            model: self.model,
            evaluations: st.evaluations(),
            results: (0..self.objectives.len())
                .map(|o| (self.objectives[o].key(), self.result_json(o)))
                .collect(),
            trajectories: morris.then_some(st.trajectories),
            levels: morris.then_some(st.levels),
            pool: morris.then_some(st.pool),
            samples: (!morris).then_some(st.samples),
            empty_accumulators: self.empty_accumulators,
        }
        .serialize(s)
    }
}

/// The raw design of a run (`design.json`: the sample of `hiirs_sensitivity`).
pub fn design_json(report: &SensitivityReport) -> Result<serde_json::Value, StudyError> {
    match &report.analysis {
        Analysis::Morris { sample, .. } => serde_json::to_value(sample),
        Analysis::Sobol { sample, .. } => serde_json::to_value(sample),
    }
    .map_err(|e| StudyError::Numerical(format!("cannot serialise the design: {e}")))
}
