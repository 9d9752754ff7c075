//! Morris screening against analytic answers.

mod common;

use std::convert::Infallible;
use std::f64::consts::PI;

use hiirs_sensitivity::morris::{self, MorrisOptions};
use hiirs_sensitivity::{evaluate, BootstrapOptions, Parameter, ParameterSpace};

fn run(
    space: &ParameterSpace,
    options: &MorrisOptions,
    model: impl Fn(&[f64]) -> Result<Vec<f64>, Infallible> + Sync,
) -> (morris::MorrisSample, morris::MorrisAnalysis) {
    let design = morris::sample(space, options).unwrap();
    let outputs = evaluate(design.points(), model, None).unwrap();
    let analysis = morris::analyze(&design, &outputs, &BootstrapOptions::with_seed(11)).unwrap();
    (design, analysis)
}

#[test]
fn linear_function_gives_coefficient_times_range_and_zero_sigma() {
    let coefficients = [2.0, -3.0, 0.5, 0.0];
    let bounds = [(0.0, 1.0), (-2.0, 5.0), (10.0, 30.0), (1.0, 2.0)];
    let space = ParameterSpace::new(
        bounds
            .iter()
            .enumerate()
            .map(|(i, &(lo, hi))| Parameter::uniform(format!("p{i}"), lo, hi))
            .collect(),
    )
    .unwrap();
    let model = |x: &[f64]| {
        let f: f64 = x.iter().zip(coefficients).map(|(x, a)| a * x).sum();
        Ok(vec![f, -2.0 * f])
    };
    for levels in [4, 6] {
        let options = MorrisOptions {
            num_levels: levels,
            ..MorrisOptions::new(25, 5)
        };
        let (design, analysis) = run(&space, &options, model);
        assert_eq!(design.points().len(), 25 * 5);
        assert_eq!(analysis.outputs.len(), 2);
        for (o, factor) in [(0, 1.0), (1, -2.0)] {
            let indices = &analysis.outputs[o];
            for i in 0..4 {
                let exact = factor * coefficients[i] * (bounds[i].1 - bounds[i].0);
                assert!(
                    (indices.mu[i] - exact).abs() < 1e-12,
                    "mu {i}: {}",
                    indices.mu[i]
                );
                assert!((indices.mu_star[i] - exact.abs()).abs() < 1e-12);
                assert!(indices.sigma[i].abs() < 1e-12);
                assert!(indices.mu_star_conf[i].abs() < 1e-12);
            }
        }
    }
}

#[test]
fn log_scale_maps_unit_interval_to_log_x() {
    let (lo, hi) = (1.0, 1000.0);
    let space = ParameterSpace::new(vec![
        Parameter::log("k", lo, hi),
        Parameter::uniform("u", 0.0, 1.0),
    ])
    .unwrap();
    let options = MorrisOptions::new(20, 9);
    // f = 3 ln k + u is linear in the unit coordinates: EE_k = 3 (ln hi − ln lo).
    let (design, analysis) = run(&space, &options, |x| Ok(vec![3.0 * x[0].ln() + x[1], x[0]]));
    for (unit, point) in design.unit_points.iter().zip(design.points()) {
        let expected = (lo.ln() + unit[0] * (hi.ln() - lo.ln())).exp();
        assert!((point[0] - expected).abs() < 1e-9 * expected);
        // ln k on the 4-level grid of [0, ln 1000].
        let level = point[0].ln() / (hi.ln() / 3.0);
        assert!((level - level.round()).abs() < 1e-9, "level {level}");
    }
    let linear_in_log = &analysis.outputs[0];
    assert!((linear_in_log.mu_star[0] - 3.0 * (hi / lo).ln()).abs() < 1e-12);
    assert!(linear_in_log.sigma[0] < 1e-12);
    assert!((linear_in_log.mu_star[1] - 1.0).abs() < 1e-12);
    // k itself is not linear in its unit coordinate: the effect varies along the grid.
    assert!(analysis.outputs[1].sigma[0] > 1.0);
}

#[test]
fn grouped_parameters_get_one_index() {
    let space = ParameterSpace::new(vec![
        Parameter::uniform("a", 0.0, 1.0).in_group("ab"),
        Parameter::uniform("c", 0.0, 4.0),
        Parameter::uniform("b", 0.0, 2.0).in_group("ab"),
    ])
    .unwrap();
    let options = MorrisOptions::new(15, 21);
    let (design, analysis) = run(&space, &options, |x| {
        Ok(vec![2.0 * x[0] + 3.0 * x[2] + x[1]])
    });
    assert_eq!(design.trajectory_len(), 3);
    assert_eq!(design.points().len(), 15 * 3);
    assert!(analysis.grouped);
    assert_eq!(analysis.names, vec!["ab".to_string(), "c".to_string()]);
    let indices = &analysis.outputs[0];
    assert_eq!(indices.mu_star.len(), 2);
    // Both members move together (same direction): EE = 2·1 + 3·2 = 8.
    assert!((indices.mu[0] - 8.0).abs() < 1e-12);
    assert!((indices.mu_star[0] - 8.0).abs() < 1e-12);
    assert!((indices.mu_star[1] - 4.0).abs() < 1e-12);
    for steps in design.steps().unwrap() {
        let mut moved: Vec<usize> = steps.iter().map(|s| s.0).collect();
        moved.sort_unstable();
        assert_eq!(moved, vec![0, 1]);
    }
    for trajectory in design.unit_points.chunks(design.trajectory_len()) {
        for pair in trajectory.windows(2) {
            let changed_a = pair[0][0] != pair[1][0];
            let changed_b = pair[0][2] != pair[1][2];
            assert_eq!(changed_a, changed_b, "group members must move together");
        }
    }
}

#[test]
fn ishigami_screening_matches_grid_analysis() {
    let space = common::ishigami_space();
    let (design, analysis) = run(&space, &MorrisOptions::new(60, 1), common::ishigami);
    let indices = &analysis.outputs[0];
    let delta = 2.0 / 3.0;
    // x2 moves between levels {-π, π/3} or {-π/3, π}: |Δ(a sin² x2)| = 0.75 a always.
    assert!((indices.mu_star[1] - 0.75 * common::ISHIGAMI_A / delta).abs() < 1e-9);
    // sin x1 always increases by √3/2 when x1 moves up by Δ (from -π to π/3 or from -π/3 to
    // π): every EE of x1 is positive and lies between the extreme values of (1 + b x3⁴).
    let step = 3f64.sqrt() / 2.0 / delta;
    let (low, high) = (
        step * (1.0 + common::ISHIGAMI_B * (PI / 3.0).powi(4)),
        step * (1.0 + common::ISHIGAMI_B * PI.powi(4)),
    );
    for effect in indices.elementary_effects.iter().map(|e| e[0]) {
        assert!(
            effect > low - 1e-9 && effect < high + 1e-9,
            "EE_x1 = {effect}"
        );
    }
    assert!((indices.mu[0] - indices.mu_star[0]).abs() < 1e-12);
    // x3 acts only through b x3⁴ sin x1: its EE is 0 or ±b (√3/2)(π⁴ − (π/3)⁴)/Δ, whose sign
    // follows sin x1, so it has a spread (interaction) and |μ| < μ*.
    let size = common::ISHIGAMI_B * (3f64.sqrt() / 2.0) * (PI.powi(4) - (PI / 3.0).powi(4)) / delta;
    for effect in indices.elementary_effects.iter().map(|e| e[2]) {
        assert!(
            effect.abs() < 1e-9 || (effect.abs() - size).abs() < 1e-9,
            "EE_x3 = {effect}"
        );
    }
    assert!(indices.sigma[2] > 1.0);
    assert!(indices.mu[2].abs() < indices.mu_star[2]);
    assert!(indices.mu_star_conf.iter().all(|&c| c > 0.0 && c < 3.0));
    assert_eq!(design.points().len(), 60 * 4);
}

#[test]
fn ranking_reports_shares_ranks_and_cumulative_shares() {
    let space = ParameterSpace::new(vec![
        Parameter::uniform("small", 0.0, 1.0),
        Parameter::uniform("large", 0.0, 1.0),
        Parameter::uniform("medium", 0.0, 1.0),
    ])
    .unwrap();
    let (_, analysis) = run(&space, &MorrisOptions::new(10, 2), |x| {
        Ok(vec![x[0] + 6.0 * x[1] - 3.0 * x[2]])
    });
    let ranking = analysis.outputs[0].ranking();
    let names: Vec<&str> = ranking.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["large", "medium", "small"]);
    assert_eq!(
        ranking.iter().map(|r| r.rank).collect::<Vec<_>>(),
        [1, 2, 3]
    );
    let shares = [0.6, 0.3, 0.1];
    let cumulative = [0.6, 0.9, 1.0];
    for (i, row) in ranking.iter().enumerate() {
        assert!((row.share - shares[i]).abs() < 1e-12);
        assert!((row.cumulative_share - cumulative[i]).abs() < 1e-12);
    }
}

fn assert_valid_trajectories(design: &morris::MorrisSample) {
    let steps = design.steps().expect("valid one-at-a-time trajectories");
    assert_eq!(steps.len(), design.options.trajectories);
    let grid = (design.options.num_levels - 1) as f64;
    for point in &design.unit_points {
        for &u in point {
            assert!((0.0..=1.0).contains(&u));
            assert!((u * grid - (u * grid).round()).abs() < 1e-9, "off-grid {u}");
        }
    }
}

#[test]
fn optimised_trajectories_are_more_spread_than_random_ones() {
    let space = ParameterSpace::new(
        (0..6)
            .map(|i| Parameter::uniform(format!("p{i}"), 0.0, 1.0))
            .collect(),
    )
    .unwrap();
    let optimised = morris::sample(
        &space,
        &MorrisOptions {
            optimisation_pool: Some(200),
            ..MorrisOptions::new(10, 3)
        },
    )
    .unwrap();
    assert_valid_trajectories(&optimised);
    let best = optimised.spread();
    for seed in 0..20 {
        let random = morris::sample(&space, &MorrisOptions::new(10, seed)).unwrap();
        assert_valid_trajectories(&random);
        assert!(
            best > random.spread(),
            "seed {seed}: {best} vs {}",
            random.spread()
        );
    }
    // Also with groups and 8 levels.
    let grouped = ParameterSpace::new(
        (0..6)
            .map(|i| Parameter::uniform(format!("p{i}"), 0.0, 1.0).in_group(format!("g{}", i / 2)))
            .collect(),
    )
    .unwrap();
    let options = MorrisOptions {
        num_levels: 8,
        optimisation_pool: Some(60),
        ..MorrisOptions::new(8, 4)
    };
    let optimised = morris::sample(&grouped, &options).unwrap();
    assert_valid_trajectories(&optimised);
    assert_eq!(optimised.trajectory_len(), 4);
    let random = morris::sample(
        &grouped,
        &MorrisOptions {
            optimisation_pool: None,
            ..options
        },
    )
    .unwrap();
    assert!(optimised.spread() > random.spread());
}

#[test]
fn sample_and_analysis_survive_json_round_trip() {
    let space = common::ishigami_space();
    let design = morris::sample(&space, &MorrisOptions::new(12, 8)).unwrap();
    let outputs = evaluate(design.points(), common::ishigami, None).unwrap();
    let json = serde_json::to_string(&design).unwrap();
    let restored: morris::MorrisSample = serde_json::from_str(&json).unwrap();
    assert_eq!(restored, design);
    let bootstrap = BootstrapOptions::with_seed(1);
    let direct = morris::analyze(&design, &outputs, &bootstrap).unwrap();
    let later = morris::analyze(&restored, &outputs, &bootstrap).unwrap();
    assert_eq!(direct, later);
    let json = serde_json::to_string(&direct).unwrap();
    let back: morris::MorrisAnalysis = serde_json::from_str(&json).unwrap();
    assert_eq!(back, direct);
}

#[test]
fn seeds_change_the_design_and_the_bootstrap() {
    let space = common::ishigami_space();
    let a = morris::sample(&space, &MorrisOptions::new(10, 1)).unwrap();
    let b = morris::sample(&space, &MorrisOptions::new(10, 2)).unwrap();
    assert_ne!(a.unit_points, b.unit_points);
    let outputs = evaluate(a.points(), common::ishigami, None).unwrap();
    let first = morris::analyze(&a, &outputs, &BootstrapOptions::with_seed(1)).unwrap();
    let same = morris::analyze(&a, &outputs, &BootstrapOptions::with_seed(1)).unwrap();
    let other = morris::analyze(&a, &outputs, &BootstrapOptions::with_seed(2)).unwrap();
    assert_eq!(first, same);
    assert_ne!(first.outputs[0].mu_star_conf, other.outputs[0].mu_star_conf);
    assert_eq!(first.outputs[0].mu_star, other.outputs[0].mu_star);
}
