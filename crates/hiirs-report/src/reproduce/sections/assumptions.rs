//! The section "Model assumptions, parameters and seeds": the decisions of docs/model.md,
//! the §6 defaults, the run's budget and seeds, and every parameter of the run.

use hiirs_config::key_spec;
use hiirs_config::ParamValue;
use hiirs_study::reproduce::Results;

use super::{num, para};
use crate::doc::{Block, Cell, Section, Table};

/// docs/model.md §6: the parameters the paper does not give, with their pinned defaults.
pub const MODEL_DEFAULTS: [(&str, f64); 15] = [
    ("hiirs.rod_diameter_ratio", 0.4),
    ("hiirs.chamber_length", 0.075),
    ("hiirs.pipe_length", 3.7),
    ("hiirs.fluid_density", 870.0),
    ("hiirs.bulk_modulus", 3.0e8),
    ("hiirs.kinematic_viscosity", 3.2e-5),
    ("hiirs.check_valve_resistance", 1.1e9),
    ("hiirs.accumulator_valve_resistance", 3.4e9),
    ("hiirs.polytropic_index", 1.4),
    ("hiirs.volumetric_efficiency", 0.9),
    ("hiirs.mechanical_efficiency", 0.9),
    ("hiirs.rotor_inertia", 2.5e-5),
    ("hiirs.emf_constant", 0.71),
    ("hiirs.torque_constant", 0.71),
    ("hiirs.internal_resistance", 0.28),
];

/// The decisions of the model specification (docs/model.md) where it departs from, or fills in, the paper.
pub const DECISIONS: [&str; 10] = [
    "M, K, C are built from the strut geometry: the paper's K[2,2] reads k_sr + k_sl, it must be k_sr + k_tr (docs/model.md §1).",
    "The anti-roll bar mount distance l_a, which the paper never gives, is 1.25 m (docs/model.md §1).",
    "The road cross-spectrum uses the modified Bessel function of the second kind K_w; the road class C roughness is c = 2.56e-6 (docs/model.md §2).",
    "The tables' bounce and roll acceleration RMS values are the frequency-weighted RMS values (docs/model.md §3).",
    "The matrix printed as Eq. 4 is the admittance; the impedance Z of Eq. 8 is its inverse; the paper's Z_A is −Z_gas in its own sign convention (docs/model.md §4).",
    "J3 is k_P times the mean-square motor flow of the shared, rectified motor (E[(|Q_l| + |Q_r|)^2] for jointly Gaussian flows); the printed \"average flow\" is dimensionally wrong (docs/model.md §5).",
    "Hydraulic parameters the paper does not give are the docs/model.md §6 defaults listed below, fitted to the paper's HIIRS results; they are assumptions.",
    "Table 5's \"Initial\" column is inconsistent with its optimised columns; the model is not tuned to it (docs/model.md §7).",
    "Table 6's optimal k_a = 7.59e4 lies outside its own range [1e4, 5e4]; our ARB searches keep to the range.",
    "Single-objective optima: the paper's GA (hiirs optimize, seeded), its best design polished by a compass search; the front: NSGA-II (hiirs pareto, seeded). The resistance R, whose range spans decades, is searched in log space.",
];

/// The section.
pub(super) fn section(r: &Results) -> Section {
    let mut model = Table::new(
        "model-assumptions",
        "docs/model.md §6: parameters the paper does not give (assumptions, fitted to Tables 5–8)",
        &["key", "value used", "default", "unit", "meaning"],
    );
    for (key, default) in MODEL_DEFAULTS {
        let used = r.config.get(key).unwrap_or(f64::NAN);
        let spec = key_spec(key);
        model.rows.push(vec![
            Cell::new(key),
            if used == default {
                Cell::new(num(used))
            } else {
                Cell::flagged(format!("{} (changed)", num(used)))
            },
            Cell::new(num(default)),
            Cell::new(spec.map(|s| s.unit).unwrap_or("")),
            Cell::new(spec.map(|s| s.meaning).unwrap_or("")),
        ]);
    }
    let mut params = Table::new(
        "parameters",
        "Every parameter of the run (the config; optimised designs change only their optimised keys)",
        &["key", "value", "unit", "meaning"],
    );
    for (key, value) in r.config.values() {
        let spec = key_spec(&key);
        params.row(vec![
            key.clone(),
            match value {
                ParamValue::Number(v) => num(v),
                ParamValue::Text(t) => t,
            },
            spec.map(|s| s.unit.to_string()).unwrap_or_default(),
            spec.map(|s| s.meaning.to_string()).unwrap_or_default(),
        ]);
    }
    let b = &r.budget;
    let mut run = Table::new(
        "run-settings",
        "Seeds and budget of this run",
        &["setting", "value"],
    );
    for (k, v) in [
        (
            "seed (Morris trajectories and bootstrap)",
            r.seed.to_string(),
        ),
        (
            "budget",
            if r.quick {
                "quick".into()
            } else {
                "full".into()
            },
        ),
        ("Morris trajectories r", b.morris_trajectories.to_string()),
        ("Morris levels p", r.sensitivity.settings.levels.to_string()),
        ("GA population (single objective)", b.population.to_string()),
        ("GA generations", b.generations.to_string()),
        ("GA seed", r.seed.to_string()),
        ("compass polish first step (unit box)", num(b.polish_step)),
        ("compass search final step (unit box)", num(b.tolerance)),
        ("NSGA-II population", b.nsga_population.to_string()),
        ("NSGA-II generations", b.nsga_generations.to_string()),
        ("NSGA-II seed", r.seed.to_string()),
        (
            "linear-vs-nonlinear seeds (first = the seed)",
            b.sim_seeds.to_string(),
        ),
        (
            "linear-vs-nonlinear record length per seed, s",
            num(b.sim_duration),
        ),
        (
            "spectrum frequencies per curve",
            b.spectra_points.to_string(),
        ),
        (
            "frequency band of the indices",
            format!(
                "{}–{} Hz",
                num(r.config.band.f_min),
                num(r.config.band.f_max)
            ),
        ),
    ] {
        run.row(vec![k.to_string(), v]);
    }
    Section {
        id: "assumptions".into(),
        title: "Model assumptions, parameters and seeds".into(),
        blocks: vec![
            para("Decisions of the model specification (docs/model.md) where the paper is ambiguous, inconsistent or silent:"),
            Block::List(DECISIONS.iter().map(|d| d.to_string()).collect()),
            Block::Table(model),
            Block::Table(run),
            Block::Table(params),
        ],
    }
}
