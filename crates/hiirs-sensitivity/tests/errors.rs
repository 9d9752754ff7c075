//! Invalid input is reported as errors with clear messages, never as panics.

mod common;

use hiirs_sensitivity::morris::{self, MorrisOptions};
use hiirs_sensitivity::sobol::{self, SobolOptions};
use hiirs_sensitivity::{BootstrapOptions, Parameter, ParameterSpace, SensitivityError};

fn space_error(parameters: Vec<Parameter>) -> SensitivityError {
    ParameterSpace::new(parameters).unwrap_err()
}

#[test]
fn bad_parameter_spaces_are_rejected_with_the_parameter_name() {
    assert_eq!(space_error(vec![]), SensitivityError::NoParameters);
    let cases = [
        (
            vec![Parameter::uniform("mass", 2.0, 1.0)],
            "parameter `mass`: lower bound 2 must be less than upper bound 1",
        ),
        (
            vec![Parameter::uniform("mass", 1.0, 1.0)],
            "parameter `mass`: lower bound 1 must be less than upper bound 1",
        ),
        (
            vec![Parameter::uniform("k", f64::NAN, 1.0)],
            "parameter `k`: bounds must be finite (lower = NaN, upper = 1)",
        ),
        (
            vec![Parameter::uniform("k", 0.0, f64::INFINITY)],
            "parameter `k`: bounds must be finite (lower = 0, upper = inf)",
        ),
        (
            vec![Parameter::log("c", 0.0, 10.0)],
            "parameter `c`: a log scale needs a positive lower bound (lower = 0)",
        ),
        (
            vec![Parameter::log("c", -1.0, 10.0)],
            "parameter `c`: a log scale needs a positive lower bound (lower = -1)",
        ),
        (
            vec![
                Parameter::uniform("a", 0.0, 1.0),
                Parameter::uniform("a", 0.0, 2.0),
            ],
            "parameter `a` is defined more than once",
        ),
        (
            vec![Parameter::uniform("", 0.0, 1.0)],
            "parameter #0 has an empty name",
        ),
        (
            vec![
                Parameter::uniform("a", 0.0, 1.0),
                Parameter::uniform("b", 0.0, 1.0).in_group("a"),
            ],
            "group `a` has the same name as an ungrouped parameter",
        ),
    ];
    for (parameters, message) in cases {
        assert_eq!(space_error(parameters).to_string(), message);
    }
    // Deserialisation validates too.
    let json = r#"{"parameters":[{"name":"m","lower":5.0,"upper":1.0}]}"#;
    let error = serde_json::from_str::<ParameterSpace>(json)
        .unwrap_err()
        .to_string();
    assert!(error.contains("parameter `m`"), "{error}");
    let json = r#"{"parameters":[{"name":"m","lower":1.0,"upper":5.0,"scale":"log","group":"g"}]}"#;
    let space: ParameterSpace = serde_json::from_str(json).unwrap();
    assert_eq!(space.factors()[0].name, "g");
}

#[test]
fn bad_settings_are_rejected() {
    let space = common::ishigami_space();
    let bad_morris = [
        MorrisOptions::new(1, 0),
        MorrisOptions {
            num_levels: 3,
            ..MorrisOptions::default()
        },
        MorrisOptions {
            num_levels: 0,
            ..MorrisOptions::default()
        },
        MorrisOptions {
            optimisation_pool: Some(5),
            ..MorrisOptions::new(10, 0)
        },
        MorrisOptions {
            optimisation_pool: Some(100_000),
            ..MorrisOptions::new(10, 0)
        },
    ];
    for options in bad_morris {
        assert!(matches!(
            morris::sample(&space, &options),
            Err(SensitivityError::InvalidSetting { .. })
        ));
    }
    for n in [0, 1, 65_537] {
        assert!(matches!(
            sobol::sample(&space, &SobolOptions::new(n, 0)),
            Err(SensitivityError::InvalidSetting {
                setting: "base_samples",
                ..
            })
        ));
    }
    let design = morris::sample(&space, &MorrisOptions::new(4, 0)).unwrap();
    let outputs = vec![vec![1.0]; design.points().len()];
    for bootstrap in [
        BootstrapOptions {
            resamples: 1,
            ..BootstrapOptions::default()
        },
        BootstrapOptions {
            confidence_level: 1.0,
            ..BootstrapOptions::default()
        },
        BootstrapOptions {
            confidence_level: f64::NAN,
            ..BootstrapOptions::default()
        },
    ] {
        assert!(matches!(
            morris::analyze(&design, &outputs, &bootstrap),
            Err(SensitivityError::InvalidSetting { .. })
        ));
    }
}

#[test]
fn bad_outputs_are_rejected_by_the_analyses() {
    let space = common::ishigami_space();
    let bootstrap = BootstrapOptions::default();
    let morris_design = morris::sample(&space, &MorrisOptions::new(4, 0)).unwrap();
    let sobol_design = sobol::sample(&space, &SobolOptions::new(16, 0)).unwrap();
    for points in [morris_design.points().len(), sobol_design.points().len()] {
        let analyze = |outputs: &[Vec<f64>]| {
            if points == morris_design.points().len() {
                morris::analyze(&morris_design, outputs, &bootstrap).map(|_| ())
            } else {
                sobol::analyze(&sobol_design, outputs, &bootstrap).map(|_| ())
            }
        };
        let good = vec![vec![1.0, 2.0]; points];
        assert!(analyze(&good).is_ok());
        assert_eq!(
            analyze(&good[1..]).unwrap_err(),
            SensitivityError::SampleCountMismatch {
                expected: points,
                got: points - 1
            }
        );
        let mut wrong_length = good.clone();
        wrong_length[5] = vec![1.0];
        assert_eq!(
            analyze(&wrong_length).unwrap_err().to_string(),
            "sample 5: the model returned 1 outputs, expected 2 (as for sample 0)"
        );
        let mut with_nan = good.clone();
        with_nan[11][1] = f64::NAN;
        assert_eq!(
            analyze(&with_nan).unwrap_err().to_string(),
            "sample 11: output 1 is not finite (NaN)"
        );
        let mut empty = good.clone();
        empty[0].clear();
        assert_eq!(
            analyze(&empty).unwrap_err(),
            SensitivityError::NoOutputs { index: 0 }
        );
    }
}

#[test]
fn tampered_samples_are_rejected() {
    let space = common::ishigami_space();
    let design = morris::sample(&space, &MorrisOptions::new(4, 0)).unwrap();
    let outputs = vec![vec![1.0]; design.points().len()];
    let bootstrap = BootstrapOptions::default();
    let mut moved_twice = design.clone();
    moved_twice.unit_points[1][0] = 0.5;
    assert!(matches!(
        morris::analyze(&moved_twice, &outputs, &bootstrap),
        Err(SensitivityError::InvalidSample { .. })
    ));
    let mut truncated = design.clone();
    truncated.unit_points.pop();
    truncated.points.pop();
    assert!(matches!(
        morris::analyze(&truncated, &outputs[1..], &bootstrap),
        Err(SensitivityError::InvalidSample { .. })
    ));
    let mut wrong_delta = design.clone();
    wrong_delta.delta = 0.5;
    assert!(morris::analyze(&wrong_delta, &outputs, &bootstrap).is_err());

    let mut sobol_design = sobol::sample(&space, &SobolOptions::new(16, 0)).unwrap();
    sobol_design.points.pop();
    let outputs = vec![vec![1.0]; sobol_design.points().len()];
    assert!(matches!(
        sobol::analyze(&sobol_design, &outputs, &bootstrap),
        Err(SensitivityError::InvalidSample { .. })
    ));
    assert!(matches!(
        space.to_physical(&[0.5]),
        Err(SensitivityError::PointDimensionMismatch {
            expected: 3,
            got: 1
        })
    ));
}
