//! The routes: the page and its assets, and the JSON API. Every handler validates its input
//! and answers a bad one with a 4xx one-line JSON error naming the culprit.

use std::collections::BTreeMap;
use std::sync::Arc;

use axum::body::Body;
use axum::extract::{Path, State as Extract};
use axum::http::{header, Method, StatusCode, Uri};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use hiirs_config::Config;
use hiirs_study::front::ParetoSettings;
use hiirs_study::passive_limit::{self, PassiveLimitSettings};
use hiirs_study::sensitivity::{SensitivityRequest, SensitivitySettings};
use hiirs_study::{Index, StudyError, SuspensionKind};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use tokio::sync::Semaphore;

use crate::fields::{fields, morris_ranges, Field};
use crate::fronts::Front;
use crate::jobs::{JobStatus, Jobs};
use crate::model::{self, DesignRequest, DesignResult, Evaluator, DEFAULT_POINTS, MAX_POINTS};
use crate::{assets, ApiError};

/// Results remembered by [`State::cached`].
pub const RECENT_RESULTS: usize = 64;

/// Largest request body, bytes (a design is a few hundred).
pub const MAX_BODY: usize = 64 * 1024;
/// Evaluations computed at once; further requests wait (bounded threads and memory).
pub const MAX_EVALUATIONS: usize = 8;
/// NSGA-II population and generations allowed from the page.
pub const FRONT_LIMITS: [(usize, usize); 2] = [(4, 200), (1, 200)];
/// Passive-limit NSGA-II population and generations allowed from the page (one run, short
/// polish: the study's computation reports no progress, so it cannot be cancelled and must
/// stay short).
pub const PASSIVE_LIMITS: [(usize, usize); 2] = [(4, 100), (1, 100)];
/// Morris trajectories allowed from the page.
pub const TRAJECTORY_LIMITS: (usize, usize) = (2, 500);

/// The server's state: the base design, its evaluator, the loaded fronts, the jobs.
pub struct State {
    base: Config,
    evaluator: Evaluator,
    fronts: Vec<Front>,
    fields: Vec<Field>,
    evaluations: Semaphore,
    /// How long a request body may take to arrive.
    body_timeout: std::time::Duration,
    /// Recent results by request (the pinned design is asked for with every slider move).
    recent: std::sync::Mutex<std::collections::VecDeque<(String, Arc<DesignResult>)>>,
    /// Background jobs.
    pub jobs: Arc<Jobs>,
}

impl State {
    /// The state of a validated base config and loaded fronts; request bodies must arrive
    /// within `body_timeout`.
    pub fn new(
        base: Config,
        fronts: Vec<Front>,
        body_timeout: std::time::Duration,
    ) -> Result<Self, StudyError> {
        Ok(Self {
            evaluator: Evaluator::new(&base)?,
            fields: fields(&base),
            base,
            fronts,
            evaluations: Semaphore::new(MAX_EVALUATIONS),
            body_timeout,
            recent: Default::default(),
            jobs: Arc::new(Jobs::default()),
        })
    }
}

impl State {
    fn recent(
        &self,
    ) -> std::sync::MutexGuard<'_, std::collections::VecDeque<(String, Arc<DesignResult>)>> {
        self.recent.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The result of a checked design, computed or remembered (`key` is the canonical text
    /// of its request; the same request always gives the same result).
    fn cached(
        &self,
        key: &str,
        design: &model::Design,
        points: usize,
    ) -> Result<Arc<DesignResult>, ApiError> {
        if let Some((_, r)) = self.recent().iter().find(|(k, _)| k == key) {
            return Ok(r.clone());
        }
        let result = Arc::new(model::compute(&self.evaluator, design, points)?);
        let mut memo = self.recent();
        if memo.len() >= RECENT_RESULTS {
            memo.pop_front();
        }
        memo.push_back((key.to_string(), result.clone()));
        Ok(result)
    }
}

/// The canonical text of a design request at a number of points (values are sorted).
fn request_key(design: &model::Design, request: &DesignRequest, points: usize) -> String {
    let values = serde_json::to_string(&request.values).unwrap_or_default();
    format!("{}|{points}|{values}", design.kind.name())
}

type Shared = Arc<State>;

/// The router of the explorer.
pub fn router(state: Shared) -> Router {
    Router::new()
        .route(
            "/",
            get(|| async { page(assets::INDEX_HTML, "text/html; charset=utf-8") }),
        )
        .route(
            "/app.js",
            get(|| async { page(assets::APP_JS, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/app.css",
            get(|| async { page(assets::APP_CSS, "text/css; charset=utf-8") }),
        )
        .route("/api/setup", get(setup))
        .route("/api/evaluate", post(evaluate))
        .route("/api/export", post(export))
        .route("/api/fronts/{id}", get(front))
        .route("/api/jobs/front", post(start_front))
        .route("/api/jobs/morris", post(start_morris))
        .route("/api/jobs/passive", post(start_passive))
        .route("/api/jobs/{id}", get(poll_job).delete(cancel_job))
        .fallback(no_route)
        .method_not_allowed_fallback(no_method)
        .layer(axum::middleware::from_fn(crate::guard::check))
        .with_state(state)
}

fn page(body: &'static str, kind: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, kind),
            (header::CACHE_CONTROL, "no-cache"),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
        .into_response()
}

async fn no_route(method: Method, uri: Uri) -> ApiError {
    ApiError::with(
        404,
        Some("route".to_string()),
        format!("no route {method} {}", uri.path()),
    )
}

async fn no_method(method: Method, uri: Uri) -> ApiError {
    ApiError::with(
        405,
        Some("method".to_string()),
        format!("{method} is not allowed on {}", uri.path()),
    )
}

/// Reads a JSON body of at most [`MAX_BODY`] bytes, arriving within the state's body
/// timeout, into `T` (unknown fields refused).
async fn read_json<T: DeserializeOwned>(state: &State, body: Body) -> Result<T, ApiError> {
    let limit = state.body_timeout;
    let bytes = tokio::time::timeout(limit, axum::body::to_bytes(body, MAX_BODY))
        .await
        .map_err(|_| {
            ApiError::with(
                408,
                Some("body".to_string()),
                format!("request body not received within {} s", limit.as_secs_f64()),
            )
        })?
        .map_err(|_| {
            ApiError::with(
                413,
                Some("body".to_string()),
                format!("request body larger than {MAX_BODY} bytes"),
            )
        })?;
    serde_json::from_slice(&bytes)
        .map_err(|e| ApiError::bad(Some("body".to_string()), format!("malformed request: {e}")))
}

/// Runs a computation on the blocking pool, at most [`MAX_EVALUATIONS`] at once.
async fn blocking<T: Send + 'static>(
    state: &State,
    work: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    let _permit = state
        .evaluations
        .acquire()
        .await
        .map_err(|_| ApiError::with(503, None, "the server is stopping"))?;
    tokio::task::spawn_blocking(work)
        .await
        .map_err(|_| ApiError::with(500, None, "the evaluation failed unexpectedly"))?
}

#[derive(Serialize)]
struct Setup<'a> {
    fields: &'a [Field],
    suspensions: Vec<SuspensionInfo>,
    indices: Vec<IndexInfo>,
    index_rows: Vec<&'static str>,
    road_classes: [&'static str; 8],
    models: [ModelInfo; 2],
    base: BaseDesign,
    fronts: Vec<FrontInfo<'a>>,
    limits: Limits,
}

/// A choice of the HIIRS's model (`hiirs.model`, docs/model.md §4 and §10) as the page
/// offers it.
#[derive(Serialize)]
struct ModelInfo {
    name: &'static str,
    label: &'static str,
    hint: &'static str,
}

/// The models of the HIIRS, the paper's first.
const MODELS: [ModelInfo; 2] = [
    ModelInfo {
        name: "linear",
        label: "linear (paper)",
        hint: "the paper's impedance chain (Table 2): linear struts, one motor per side",
    },
    ModelInfo {
        name: "equivalent",
        label: "equivalent-linear (rectified, shared motor)",
        hint: "the rectified circuit with one motor for both struts, linearised for the road's statistics",
    },
];

#[derive(Serialize)]
struct SuspensionInfo {
    name: &'static str,
    label: &'static str,
}

/// The rows of the page's table of indices, in its order: the three of the paper and the
/// weighted accelerations (the pressure margin of TS and ARB is no number to compare).
const INDEX_ROWS: [Index; 5] = [
    Index::RideComfort,
    Index::RoadHolding,
    Index::HarvestedPower,
    Index::BounceAcceleration,
    Index::RollAcceleration,
];

#[derive(Serialize)]
struct IndexInfo {
    key: &'static str,
    symbol: &'static str,
    unit: &'static str,
    label: &'static str,
    maximised: bool,
}

#[derive(Serialize)]
struct BaseDesign {
    suspension: SuspensionKind,
    values: BTreeMap<&'static str, f64>,
    road_class: Option<String>,
    /// The HIIRS's model of the base config (`hiirs.model`).
    model: &'static str,
}

#[derive(Serialize)]
struct FrontInfo<'a> {
    id: usize,
    name: &'a str,
    points: usize,
}

#[derive(Serialize)]
struct Limits {
    body_bytes: usize,
    points: usize,
    population: (usize, usize),
    generations: (usize, usize),
    trajectories: (usize, usize),
}

/// `GET /api/setup`: the panel's fields, the base design, the fronts, the limits.
async fn setup(Extract(state): Extract<Shared>) -> Response {
    let setup = Setup {
        fields: &state.fields,
        suspensions: SuspensionKind::ALL
            .iter()
            .map(|k| SuspensionInfo {
                name: k.name(),
                label: k.label(),
            })
            .collect(),
        indices: Index::ALL
            .iter()
            .map(|&i| IndexInfo {
                key: i.key(),
                symbol: i.symbol(),
                unit: i.unit(),
                label: i.label(),
                maximised: i.maximised(),
            })
            .collect(),
        index_rows: INDEX_ROWS.iter().map(|i| i.key()).collect(),
        road_classes: ["A", "B", "C", "D", "E", "F", "G", "H"],
        models: MODELS,
        base: BaseDesign {
            suspension: SuspensionKind::Hiirs,
            values: state.fields.iter().map(|f| (f.key, f.value)).collect(),
            road_class: state.base.values().get("road.class").map(|v| match v {
                hiirs_config::ParamValue::Text(t) => t.clone(),
                hiirs_config::ParamValue::Number(n) => n.to_string(),
            }),
            model: state.base.hiirs_model.name(),
        },
        fronts: state
            .fronts
            .iter()
            .enumerate()
            .map(|(id, f)| FrontInfo {
                id,
                name: &f.name,
                points: f.front.len(),
            })
            .collect(),
        limits: Limits {
            body_bytes: MAX_BODY,
            points: MAX_POINTS,
            population: FRONT_LIMITS[0],
            generations: FRONT_LIMITS[1],
            trajectories: TRAJECTORY_LIMITS,
        },
    };
    Json(setup).into_response()
}

/// The body of `POST /api/evaluate`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EvaluateRequest {
    current: DesignRequest,
    #[serde(default)]
    pinned: Option<DesignRequest>,
    #[serde(default)]
    points: Option<usize>,
}

#[derive(Serialize)]
struct EvaluateResponse {
    current: Arc<DesignResult>,
    pinned: Option<Arc<DesignResult>>,
}

fn check_points(points: Option<usize>) -> Result<usize, ApiError> {
    let points = points.unwrap_or(DEFAULT_POINTS);
    if !(2..=MAX_POINTS).contains(&points) {
        return Err(ApiError::with(
            422,
            Some("points".to_string()),
            format!("points {points}: expected 2 to {MAX_POINTS}"),
        ));
    }
    Ok(points)
}

/// `POST /api/evaluate`: the current design (and the pinned one) with indices, spectra and
/// impedance.
async fn evaluate(Extract(state): Extract<Shared>, body: Body) -> Result<Response, ApiError> {
    let request: EvaluateRequest = read_json(&state, body).await?;
    let points = check_points(request.points)?;
    let current = model::parse_design(&state.base, &request.current, None)?;
    let pinned = match &request.pinned {
        Some(p) => Some(model::parse_design(&state.base, p, Some("pinned design"))?),
        None => None,
    };
    let current_key = request_key(&current, &request.current, points);
    let pinned_key = request
        .pinned
        .as_ref()
        .zip(pinned.as_ref())
        .map(|(r, d)| request_key(d, r, points));
    let shared = state.clone();
    let response = blocking(&state, move || {
        Ok(EvaluateResponse {
            current: shared.cached(&current_key, &current, points)?,
            pinned: match (pinned, pinned_key) {
                (Some(p), Some(k)) => Some(shared.cached(&k, &p, points)?),
                _ => None,
            },
        })
    })
    .await?;
    Ok(Json(response).into_response())
}

/// `POST /api/export`: the design as TOML for `--config` (text/plain).
async fn export(Extract(state): Extract<Shared>, body: Body) -> Result<Response, ApiError> {
    let request: DesignRequest = read_json(&state, body).await?;
    let design = model::parse_design(&state.base, &request, None)?;
    let text = format!(
        "# Exported by the hiirs explorer; suspension {} (use --suspension {}).\n{}",
        design.kind.label(),
        design.kind.name(),
        hiirs_config::config_toml(&design.config)
    );
    Ok((
        [
            (header::CONTENT_TYPE, "application/toml; charset=utf-8"),
            (
                header::CONTENT_DISPOSITION,
                "attachment; filename=\"design.toml\"",
            ),
        ],
        text,
    )
        .into_response())
}

fn parse_id(text: &str, what: &str) -> Result<u64, ApiError> {
    text.parse::<u64>().map_err(|_| {
        ApiError::bad(
            Some("id".to_string()),
            format!("{what} '{text}': expected a number"),
        )
    })
}

/// `GET /api/fronts/{id}`: a front named on the command line.
async fn front(
    Extract(state): Extract<Shared>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let n = parse_id(&id, "front")?;
    let front = usize::try_from(n)
        .ok()
        .and_then(|n| state.fronts.get(n))
        .ok_or_else(|| {
            ApiError::not_found(format!(
                "front {n}: {} fronts were loaded",
                state.fronts.len()
            ))
        })?;
    Ok(Json(front).into_response())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrontJob {
    #[serde(default)]
    design: DesignRequest,
    #[serde(default)]
    population: Option<usize>,
    #[serde(default)]
    generations: Option<usize>,
    #[serde(default)]
    seed: Option<u64>,
}

fn within(key: &str, value: usize, (lo, hi): (usize, usize)) -> Result<usize, ApiError> {
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ApiError::with(
            422,
            Some(key.to_string()),
            format!("{key} {value}: expected {lo} to {hi}"),
        ))
    }
}

/// `POST /api/jobs/front`: NSGA-II over R, D_c, q_m (the paper's ranges) at the design.
async fn start_front(
    Extract(state): Extract<Shared>,
    body: Body,
) -> Result<(StatusCode, Json<JobStatus>), ApiError> {
    let request: FrontJob = read_json(&state, body).await?;
    let design = model::parse_design(&state.base, &request.design, None)?;
    let settings = ParetoSettings {
        population: within(
            "population",
            request.population.unwrap_or(40),
            FRONT_LIMITS[0],
        )?,
        generations: within(
            "generations",
            request.generations.unwrap_or(30),
            FRONT_LIMITS[1],
        )?,
        seed: request.seed.unwrap_or(hiirs_study::DEFAULT_SEED),
        ..ParetoSettings::default()
    };
    let config = design.config;
    let status = state.jobs.start(
        "front",
        Box::new(move |progress| {
            let report = hiirs_study::front::run(&config, &settings, progress)?;
            to_value(&report)
        }),
    )?;
    Ok((StatusCode::ACCEPTED, Json(status)))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MorrisJob {
    #[serde(default)]
    design: DesignRequest,
    #[serde(default)]
    trajectories: Option<usize>,
    #[serde(default)]
    seed: Option<u64>,
}

/// `POST /api/jobs/morris`: Morris screening of the suspension's parameters over the
/// sliders' travels, at the design.
async fn start_morris(
    Extract(state): Extract<Shared>,
    body: Body,
) -> Result<(StatusCode, Json<JobStatus>), ApiError> {
    let request: MorrisJob = read_json(&state, body).await?;
    let design = model::parse_design(&state.base, &request.design, None)?;
    let ranges = morris_ranges(&state.base, design.kind);
    let study_request = SensitivityRequest {
        parameters: ranges.iter().map(|r| r.0.clone()).collect(),
        bounds: ranges
            .iter()
            .map(|(k, lo, hi)| hiirs_study::KeyRange::new(k.clone(), *lo, *hi))
            .collect(),
        trajectories: Some(within(
            "trajectories",
            request.trajectories.unwrap_or(50),
            TRAJECTORY_LIMITS,
        )?),
        seed: request.seed.unwrap_or(hiirs_study::DEFAULT_SEED),
        suspension: design.kind,
        ..SensitivityRequest::default()
    };
    let settings = SensitivitySettings::from_request(&study_request)?;
    settings.check_base(&design.config)?;
    let config = design.config;
    let status = state.jobs.start(
        "morris",
        Box::new(move |progress| {
            let report = hiirs_study::sensitivity::run(&config, &settings, progress)?;
            to_value(&report)
        }),
    )?;
    Ok((StatusCode::ACCEPTED, Json(status)))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PassiveJob {
    #[serde(default)]
    design: DesignRequest,
    #[serde(default)]
    population: Option<usize>,
    #[serde(default)]
    generations: Option<usize>,
}

/// `POST /api/jobs/passive`: the passive limit (the best J1 of any passive linear strut
/// network at each J2) for the design's car and road, one short NSGA-II run.
async fn start_passive(
    Extract(state): Extract<Shared>,
    body: Body,
) -> Result<(StatusCode, Json<JobStatus>), ApiError> {
    let request: PassiveJob = read_json(&state, body).await?;
    let design = model::parse_design(&state.base, &request.design, None)?;
    let settings = PassiveLimitSettings {
        population: within(
            "population",
            request.population.unwrap_or(40),
            PASSIVE_LIMITS[0],
        )?,
        generations: within(
            "generations",
            request.generations.unwrap_or(40),
            PASSIVE_LIMITS[1],
        )?,
        restarts: 1,
        polish_evaluations: 300,
        ..PassiveLimitSettings::default()
    };
    let config = design.config;
    let status = state.jobs.start(
        "passive",
        Box::new(move |progress| {
            let limit = passive_limit::run(&config, &settings, progress)?;
            to_value(&limit)
        }),
    )?;
    Ok((StatusCode::ACCEPTED, Json(status)))
}

fn to_value<T: Serialize>(value: &T) -> Result<serde_json::Value, StudyError> {
    serde_json::to_value(value)
        .map_err(|e| StudyError::Numerical(format!("cannot write the result: {e}")))
}

fn job(state: &State, id: &str) -> Result<Arc<crate::jobs::Job>, ApiError> {
    let n = parse_id(id, "job")?;
    state.jobs.get(n).ok_or_else(|| {
        ApiError::not_found(format!(
            "job {n}: no such job (finished jobs are kept for five minutes)"
        ))
    })
}

/// `GET /api/jobs/{id}`: progress, then the result.
async fn poll_job(
    Extract(state): Extract<Shared>,
    Path(id): Path<String>,
) -> Result<Json<JobStatus>, ApiError> {
    Ok(Json(job(&state, &id)?.poll()))
}

/// `DELETE /api/jobs/{id}`: cancels a job.
async fn cancel_job(
    Extract(state): Extract<Shared>,
    Path(id): Path<String>,
) -> Result<Json<JobStatus>, ApiError> {
    let job = job(&state, &id)?;
    job.cancel("cancelled on request");
    Ok(Json(job.poll()))
}
