// Shared test models (included with `mod common;`).
#![allow(dead_code)]

use std::convert::Infallible;
use std::f64::consts::PI;

use hiirs_sensitivity::{Parameter, ParameterSpace};

pub const ISHIGAMI_A: f64 = 7.0;
pub const ISHIGAMI_B: f64 = 0.1;

pub fn ishigami_space() -> ParameterSpace {
    ParameterSpace::new(vec![
        Parameter::uniform("x1", -PI, PI),
        Parameter::uniform("x2", -PI, PI),
        Parameter::uniform("x3", -PI, PI),
    ])
    .unwrap()
}

pub fn ishigami(x: &[f64]) -> Result<Vec<f64>, Infallible> {
    Ok(vec![
        x[0].sin() + ISHIGAMI_A * x[1].sin().powi(2) + ISHIGAMI_B * x[2].powi(4) * x[0].sin(),
    ])
}

/// Analytic (S1, ST) of the Ishigami function.
pub fn ishigami_indices() -> ([f64; 3], [f64; 3]) {
    let (a, b) = (ISHIGAMI_A, ISHIGAMI_B);
    let v1 = 0.5 * (1.0 + b * PI.powi(4) / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * PI.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

pub const G_A: [f64; 8] = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];

pub fn g_space() -> ParameterSpace {
    ParameterSpace::new(
        (0..G_A.len())
            .map(|i| Parameter::uniform(format!("x{}", i + 1), 0.0, 1.0))
            .collect(),
    )
    .unwrap()
}

pub fn g_function(x: &[f64]) -> Result<Vec<f64>, Infallible> {
    Ok(vec![x
        .iter()
        .zip(G_A)
        .map(|(&xi, a)| ((4.0 * xi - 2.0).abs() + a) / (1.0 + a))
        .product()])
}

/// Analytic (S1, ST) of the Sobol' G-function.
pub fn g_indices() -> (Vec<f64>, Vec<f64>) {
    let partial: Vec<f64> = G_A
        .iter()
        .map(|a| 1.0 / (3.0 * (1.0 + a).powi(2)))
        .collect();
    let v = partial.iter().map(|vi| 1.0 + vi).product::<f64>() - 1.0;
    let first = partial.iter().map(|vi| vi / v).collect();
    let total = (0..partial.len())
        .map(|i| {
            partial[i]
                * (0..partial.len())
                    .filter(|&j| j != i)
                    .map(|j| 1.0 + partial[j])
                    .product::<f64>()
                / v
        })
        .collect();
    (first, total)
}
