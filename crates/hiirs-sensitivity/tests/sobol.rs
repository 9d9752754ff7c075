//! Sobol' indices against analytic answers.

mod common;

use hiirs_sensitivity::sobol::{self, SobolOptions};
use hiirs_sensitivity::{evaluate, BootstrapOptions, Parameter, ParameterSpace};

const TOLERANCE: f64 = 0.03;

fn check(name: &str, estimate: &[f64], conf: &[f64], exact: &[f64]) {
    println!("{name}: estimate {estimate:.4?} ± {conf:.4?}, exact {exact:.4?}");
    for i in 0..exact.len() {
        assert!(
            (estimate[i] - exact[i]).abs() < TOLERANCE,
            "{name}[{i}] = {} vs {}",
            estimate[i],
            exact[i]
        );
        assert!(
            conf[i] > 0.0 && conf[i] < 0.05,
            "{name}[{i}] conf {}",
            conf[i]
        );
        // The error is consistent with the bootstrap confidence interval.
        assert!(
            (estimate[i] - exact[i]).abs() <= 2.0 * conf[i] + 1e-3,
            "{name}[{i}] outside its confidence interval"
        );
    }
}

#[test]
fn ishigami_indices_match_analytic_values() {
    let space = common::ishigami_space();
    let design = sobol::sample(&space, &SobolOptions::new(8192, 2024)).unwrap();
    assert_eq!(design.points().len(), 8192 * 5);
    let outputs = evaluate(design.points(), common::ishigami, None).unwrap();
    let analysis = sobol::analyze(&design, &outputs, &BootstrapOptions::with_seed(3)).unwrap();
    let indices = &analysis.outputs[0];
    let (first, total) = common::ishigami_indices();
    assert!((first[0] - 0.3139).abs() < 1e-4 && (total[2] - 0.2437).abs() < 1e-4);
    check(
        "S1",
        &indices.first_order,
        &indices.first_order_conf,
        &first,
    );
    check(
        "ST",
        &indices.total_order,
        &indices.total_order_conf,
        &total,
    );
    // Exact variance: a²/8 + b π⁴/5 + b² π⁸/18 + 1/2.
    let pi = std::f64::consts::PI;
    let variance = 49.0 / 8.0 + 0.1 * pi.powi(4) / 5.0 + 0.01 * pi.powi(8) / 18.0 + 0.5;
    assert!((indices.variance / variance - 1.0).abs() < 0.03);
}

#[test]
fn g_function_indices_match_analytic_values() {
    let space = common::g_space();
    let design = sobol::sample(&space, &SobolOptions::new(8192, 7)).unwrap();
    let outputs = evaluate(design.points(), common::g_function, None).unwrap();
    let analysis = sobol::analyze(&design, &outputs, &BootstrapOptions::with_seed(5)).unwrap();
    let indices = &analysis.outputs[0];
    let (first, total) = common::g_indices();
    assert!(
        (first[0] - 0.716).abs() < 1e-3,
        "analytic S1 of x1: {}",
        first[0]
    );
    check(
        "S1",
        &indices.first_order,
        &indices.first_order_conf,
        &first,
    );
    check(
        "ST",
        &indices.total_order,
        &indices.total_order_conf,
        &total,
    );
}

#[test]
fn additive_model_with_two_outputs() {
    // f = 1·x1 + 2·x2 + 3·x3 on [0,1]³ (log-scaled x3 enters as ln x3 on [1, e]):
    // S1 = ST = c_i² / Σ c².
    let space = ParameterSpace::new(vec![
        Parameter::uniform("x1", 0.0, 1.0),
        Parameter::uniform("x2", -1.0, 0.0),
        Parameter::log("x3", 1.0, std::f64::consts::E),
    ])
    .unwrap();
    let design = sobol::sample(&space, &SobolOptions::new(4096, 1)).unwrap();
    let outputs = evaluate(
        design.points(),
        |x| {
            Ok::<_, std::convert::Infallible>(vec![x[0] + 2.0 * x[1] + 3.0 * x[2].ln(), 5.0 * x[0]])
        },
        None,
    )
    .unwrap();
    let analysis = sobol::analyze(&design, &outputs, &BootstrapOptions::with_seed(1)).unwrap();
    let exact = [1.0 / 14.0, 4.0 / 14.0, 9.0 / 14.0];
    let first = &analysis.outputs[0];
    check("S1", &first.first_order, &first.first_order_conf, &exact);
    check("ST", &first.total_order, &first.total_order_conf, &exact);
    let only_x1 = &analysis.outputs[1];
    assert!((only_x1.first_order[0] - 1.0).abs() < 0.01);
    assert!((only_x1.total_order[0] - 1.0).abs() < 0.01);
    // x2, x3 do not affect output 1: AB_i rows give identical outputs, ST is exactly 0.
    assert_eq!(only_x1.total_order[1], 0.0);
    assert_eq!(only_x1.total_order[2], 0.0);
}

#[test]
fn saltelli_design_structure() {
    let space = common::g_space();
    let d = space.dimension();
    let design = sobol::sample(&space, &SobolOptions::new(64, 3)).unwrap();
    assert_eq!(design.points().len(), 64 * (d + 2));
    for block in design.points().chunks(d + 2) {
        let (a, b) = (&block[0], &block[d + 1]);
        for (i, ab) in block[1..=d].iter().enumerate() {
            for j in 0..d {
                assert_eq!(ab[j], if i == j { b[j] } else { a[j] });
            }
        }
        assert!(a.iter().chain(b).all(|&u| u > 0.0 && u < 1.0));
    }
    // Owen-scrambled Sobol' net: each coordinate of the 64 A rows has one point per 1/64 cell.
    for j in 0..d {
        let mut cells: Vec<usize> = design
            .points()
            .chunks(d + 2)
            .map(|block| (block[0][j] * 64.0) as usize)
            .collect();
        cells.sort_unstable();
        assert_eq!(cells, (0..64).collect::<Vec<_>>());
    }
    let other = sobol::sample(&space, &SobolOptions::new(64, 4)).unwrap();
    assert_ne!(design.points, other.points);
}

#[test]
fn constant_output_has_zero_indices() {
    let space = common::ishigami_space();
    let design = sobol::sample(&space, &SobolOptions::new(128, 0)).unwrap();
    let outputs = vec![vec![4.0]; design.points().len()];
    let analysis = sobol::analyze(&design, &outputs, &BootstrapOptions::default()).unwrap();
    assert_eq!(analysis.outputs[0].variance, 0.0);
    assert!(analysis.outputs[0].first_order.iter().all(|&s| s == 0.0));
}

#[test]
fn more_than_128_parameters_are_padded_not_rejected() {
    let space = ParameterSpace::new(
        (0..130)
            .map(|i| Parameter::uniform(format!("x{i}"), 0.0, 1.0))
            .collect(),
    )
    .unwrap();
    let design = sobol::sample(&space, &SobolOptions::new(8, 1)).unwrap();
    assert_eq!(design.points().len(), 8 * 132);
    let (a, b) = (&design.points()[0], &design.points()[131]);
    assert!(a.iter().chain(b).all(|&u| u > 0.0 && u < 1.0));
    // Dimensions 256.. (B's last columns) reuse Sobol' dimensions 0.. with another seed.
    assert_ne!(&b[126..130], &a[0..4]);
}
