//! Property tests: exact Morris effects of linear models for arbitrary bounds, levels and seeds.

use std::convert::Infallible;

use hiirs_sensitivity::morris::{self, MorrisOptions};
use hiirs_sensitivity::{evaluate, BootstrapOptions, Parameter, ParameterSpace};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn morris_effects_of_linear_models_are_exact(
        terms in prop::collection::vec((-10.0f64..10.0, -50.0f64..50.0, 0.1f64..20.0), 1..7),
        half_levels in 1usize..5,
        trajectories in 2usize..12,
        seed in any::<u64>(),
        pool in prop::option::of(0usize..20),
    ) {
        let space = ParameterSpace::new(
            terms
                .iter()
                .enumerate()
                .map(|(i, &(_, lo, width))| Parameter::uniform(format!("p{i}"), lo, lo + width))
                .collect(),
        )
        .unwrap();
        let options = MorrisOptions {
            trajectories,
            num_levels: 2 * half_levels,
            optimisation_pool: pool.map(|extra| trajectories + extra),
            seed,
        };
        let design = morris::sample(&space, &options).unwrap();
        prop_assert_eq!(design.points().len(), trajectories * (terms.len() + 1));
        let model = |x: &[f64]| {
            Ok::<_, Infallible>(vec![x.iter().zip(&terms).map(|(x, t)| t.0 * x).sum()])
        };
        let outputs = evaluate(design.points(), model, None).unwrap();
        let analysis = morris::analyze(&design, &outputs, &BootstrapOptions::with_seed(seed)).unwrap();
        let indices = &analysis.outputs[0];
        for (i, &(a, _, width)) in terms.iter().enumerate() {
            let scale = 1e-11 * (1.0 + terms.iter().map(|t| t.0.abs() * (t.1.abs() + t.2)).sum::<f64>());
            prop_assert!((indices.mu[i] - a * width).abs() < scale);
            prop_assert!((indices.mu_star[i] - a.abs() * width).abs() < scale);
            prop_assert!(indices.sigma[i] < scale);
        }
    }
}
