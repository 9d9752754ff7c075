//! The Gaussian expectations the equivalent-linear HIIRS rests on (docs/model.md §10,
//! `hiirs_model::equivalent`), each checked against a seeded Monte Carlo: 10⁶ draws per case
//! (ChaCha8, fixed seeds), the closed form within 5 standard errors of the sample estimate
//! (a false failure has probability < 6e-7 per case; the seeds make the outcome fixed).
//! Every case also asserts that its standard error is small against the quantity, so that a
//! loose estimate cannot pass a wrong formula.
//!
//! The formulas are the model's own (`hiirs_model::gaussian`, which `equivalent.rs` calls).
//! The last tests read expectations back from the model's public outputs
//! (`OperatingPoint::motor_flow`, `EquivalentStrut::response`), so that a model that departs
//! from the formula fails here too.

use hiirs_model::gaussian::{
    coulomb_gain, cov_abs, mean_abs, mean_abs_product, normal_cdf, shortfall, sign_correlation,
    signed_abs_gain, var_abs,
};

use hiirs_model::{CircuitParams, EquivalentStrut, HiirsParams, StrutStatistics, C64};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Draws per Monte Carlo case.
const DRAWS: usize = 1_000_000;
/// Standard errors within which a closed form must lie.
const TOLERANCE_SE: f64 = 5.0;

// ---------------------------------------------------------------------------------------
// The formulas under test, as the model writes them.
// ---------------------------------------------------------------------------------------

// The formulas under test are the model's own: `hiirs_model::gaussian`.

/// Stein's lemma for the rectified pressure term: for zero-mean jointly Gaussian `(a, b, c)`
/// of covariance `cov`, `E[sgn(a)|b| c] = Cov(a,c)·(2/π)(σ_b/σ_a)√(1−ρ_ab²) +
/// Cov(b,c)·(2/π) asin ρ_ab` (the α and β terms of `EquivalentStrut::new`'s Coulomb gain and
/// of the sign correlation in `EquivalentStrut::response`).
fn stein_rectified(cov: &[[f64; 3]; 3]) -> f64 {
    let (sa, sb) = (cov[0][0].sqrt(), cov[1][1].sqrt());
    let rho = (cov[0][1] / (sa * sb)).clamp(-1.0, 1.0);
    cov[0][2] * signed_abs_gain(sa, sb, rho) + cov[1][2] * sign_correlation(rho)
}

/// The resistive limit of the shared motor, `F_l = R(v_l + sgn(v_l)|v_r|)`: the equivalent
/// gains `[R(1 + (2/π)(σ_r/σ_l)√(1−ρ²)), R(2/π) asin ρ]` on `[v_l, v_r]` (Stein's lemma with
/// `c = v_l, v_r`; the memoryless case of `EquivalentStrut::new`'s gains).
fn resistive_gains(r: f64, sl: f64, sr: f64, rho: f64) -> [f64; 2] {
    [
        r * (1.0 + signed_abs_gain(sl, sr, rho)),
        r * sign_correlation(rho),
    ]
}

// ---------------------------------------------------------------------------------------
// Monte Carlo helpers.
// ---------------------------------------------------------------------------------------

/// A Monte Carlo estimate and its standard error.
#[derive(Debug, Clone, Copy)]
struct Estimate {
    value: f64,
    se: f64,
}

impl Estimate {
    /// The sample mean of `values` and its standard error.
    fn mean_of(values: impl Iterator<Item = f64>) -> Self {
        let (mut n, mut mean, mut m2) = (0.0, 0.0, 0.0);
        for x in values {
            n += 1.0;
            let d = x - mean;
            mean += d / n;
            m2 += d * (x - mean);
        }
        Estimate {
            value: mean,
            se: (m2 / (n - 1.0) / n).sqrt(),
        }
    }

    /// Asserts `expected` lies within [`TOLERANCE_SE`] standard errors and the standard error
    /// is below `resolution` (absolute), and prints the comparison.
    fn check(&self, what: &str, expected: f64, resolution: f64) {
        let z = (self.value - expected) / self.se;
        println!(
            "{what}: MC {:.6} ± {:.6}, formula {expected:.6} ({z:+.2} SE)",
            self.value, self.se
        );
        assert!(
            z.abs() <= TOLERANCE_SE,
            "{what}: formula {expected} is {z:.2} standard errors from the Monte Carlo {} ± {}",
            self.value,
            self.se
        );
        assert!(
            self.se <= resolution,
            "{what}: standard error {} above the resolution {resolution}",
            self.se
        );
    }
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

/// `DRAWS` pairs `(X, Y)` of RMS `(sx, sy)` and correlation `rho`:
/// `X = σx Z₁`, `Y = σy(ρZ₁ + √(1−ρ²)Z₂)`.
fn correlated_pairs(seed: u64, sx: f64, sy: f64, rho: f64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let c = (1.0 - rho * rho).sqrt();
    (0..DRAWS)
        .map(|_| {
            let (z1, z2) = (normal(&mut rng), normal(&mut rng));
            (sx * z1, sy * (rho * z1 + c * z2))
        })
        .collect()
}

/// `DRAWS` zero-mean Gaussian triples `L z` of covariance `L Lᵀ`, `L` lower triangular.
fn triples(seed: u64, l: &[[f64; 3]; 3]) -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..DRAWS)
        .map(|_| {
            let z = [normal(&mut rng), normal(&mut rng), normal(&mut rng)];
            let mut x = [0.0; 3];
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = (0..=i).map(|j| l[i][j] * z[j]).sum();
            }
            x
        })
        .collect()
}

fn covariance_of(l: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut cov = [[0.0; 3]; 3];
    for (i, row) in cov.iter_mut().enumerate() {
        for (j, c) in row.iter_mut().enumerate() {
            *c = (0..3).map(|k| l[i][k] * l[j][k]).sum();
        }
    }
    cov
}

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

// ---------------------------------------------------------------------------------------
// 1–4: the moments of rectified and signed Gaussians.
// ---------------------------------------------------------------------------------------

/// `E|X| = σ√(2/π)` and `Var|X| = σ²(1 − 2/π)`, at a strut's RMS velocity and at unit scale.
#[test]
fn mean_and_variance_of_the_rectified_velocity() {
    for (seed, sigma) in [(11u64, 0.09), (12, 1.7)] {
        let x = correlated_pairs(seed, sigma, 1.0, 0.0);
        let abs = Estimate::mean_of(x.iter().map(|p| p.0.abs()));
        abs.check(&format!("E|X|, σ {sigma}"), mean_abs(sigma), 2e-3 * sigma);
        let var = Estimate::mean_of(x.iter().map(|p| (p.0.abs() - abs.value).powi(2)));
        var.check(
            &format!("Var|X|, σ {sigma}"),
            var_abs(sigma),
            3e-3 * sigma * sigma,
        );
    }
}

/// The arcsine law across the range of correlations, and the product-moment ρ it is not.
#[test]
fn sign_correlation_follows_the_arcsine_law() {
    for (seed, rho) in [
        (21u64, -0.95f64),
        (22, -0.6),
        (23, -0.2),
        (24, 0.0),
        (25, 0.3),
        (26, 0.7),
        (27, 0.95),
    ] {
        let xy = correlated_pairs(seed, 0.09, 0.13, rho);
        let est = Estimate::mean_of(xy.iter().map(|&(x, y)| sgn(x) * sgn(y)));
        est.check(
            &format!("E[sgn X sgn Y], ρ {rho:+.2}"),
            sign_correlation(rho),
            1.5e-3,
        );
        if rho != 0.0 {
            assert!(
                (est.value - rho).abs() > 10.0 * est.se,
                "ρ {rho}: the estimate does not separate the arcsine law from ρ"
            );
        }
    }
}

/// `E|X||Y|` and `Cov(|X|,|Y|)` of two rectified, correlated velocities of unequal RMS.
#[test]
fn product_and_covariance_of_two_rectified_velocities() {
    let (sx, sy) = (0.4, 1.3);
    for (seed, rho) in [
        (31u64, -0.9f64),
        (32, -0.4),
        (33, 0.0),
        (34, 0.5),
        (35, 0.85),
    ] {
        let xy = correlated_pairs(seed, sx, sy, rho);
        let product = Estimate::mean_of(xy.iter().map(|&(x, y)| x.abs() * y.abs()));
        product.check(
            &format!("E|X||Y|, ρ {rho:+.2}"),
            mean_abs_product(sx, sy, rho),
            2e-3 * sx * sy,
        );
        let mx = Estimate::mean_of(xy.iter().map(|p| p.0.abs())).value;
        let my = Estimate::mean_of(xy.iter().map(|p| p.1.abs())).value;
        let cov = Estimate::mean_of(xy.iter().map(|&(x, y)| (x.abs() - mx) * (y.abs() - my)));
        cov.check(
            &format!("Cov(|X|,|Y|), ρ {rho:+.2}"),
            cov_abs(sx, sy, rho),
            2e-3 * sx * sy,
        );
    }
}

/// The Coulomb gain `E[sgn(V) V]/E[V²]`: the ratio of two sample means, its standard error by
/// the delta method (`(|v| − g v²)/E[V²]` per draw).
#[test]
fn coulomb_gain_of_a_gaussian_velocity() {
    for (seed, sigma) in [(41u64, 0.09), (42, 1.7)] {
        let v = correlated_pairs(seed, sigma, 1.0, 0.0);
        let abs = Estimate::mean_of(v.iter().map(|p| sgn(p.0) * p.0)).value;
        let square = Estimate::mean_of(v.iter().map(|p| p.0 * p.0)).value;
        let gain = abs / square;
        let spread = Estimate::mean_of(v.iter().map(|p| (p.0.abs() - gain * p.0 * p.0) / square));
        let est = Estimate {
            value: gain,
            se: spread.se,
        };
        est.check(
            &format!("E[sgn(V)V]/E[V²], σ {sigma}"),
            coulomb_gain(sigma),
            2e-3 / sigma,
        );
    }
}

// ---------------------------------------------------------------------------------------
// 5: Stein's lemma for the rectified pressure term.
// ---------------------------------------------------------------------------------------

/// `E[sgn(a)|b| c]` for several covariances of `(a, b, c)` (given by their Cholesky factors):
/// independent `a, b`; strongly and weakly correlated, of either sign; and `b = a`, where
/// `sgn(a)|a| = a` and the expectation is `Cov(a, c)` (the α term vanishes with `√(1−ρ²)`).
#[test]
fn steins_lemma_for_the_rectified_pressure_term() {
    let factors: [(&str, [[f64; 3]; 3]); 5] = [
        (
            "a, b independent",
            [[1.0, 0.0, 0.0], [0.0, 0.7, 0.0], [0.5, -0.4, 0.8]],
        ),
        (
            "ρ_ab +0.8",
            [[0.09, 0.0, 0.0], [0.096, 0.072, 0.0], [0.03, 0.05, 0.06]],
        ),
        (
            "ρ_ab −0.5",
            [[1.3, 0.0, 0.0], [-0.3, 0.52, 0.0], [-0.7, 0.9, 0.4]],
        ),
        (
            "ρ_ab +0.2, c ⟂ a",
            [[0.8, 0.0, 0.0], [0.2, 0.98, 0.0], [0.0, 1.1, 0.3]],
        ),
        (
            "b = a",
            [[0.6, 0.0, 0.0], [0.6, 0.0, 0.0], [0.45, 0.3, 0.0]],
        ),
    ];
    for (seed, (name, l)) in (51u64..).zip(factors) {
        let cov = covariance_of(&l);
        let expected = stein_rectified(&cov);
        let scale = (cov[0][0] * cov[1][1] * cov[2][2]).powf(1.0 / 3.0).sqrt();
        let x = triples(seed, &l);
        let est = Estimate::mean_of(x.iter().map(|t| sgn(t[0]) * t[1].abs() * t[2]));
        est.check(&format!("E[sgn(a)|b|c], {name}"), expected, 3e-3 * scale);
        if name == "b = a" {
            assert!((expected - cov[0][2]).abs() <= 1e-12 * cov[0][2].abs());
        }
    }
}

// ---------------------------------------------------------------------------------------
// 6: the resistive limit, by least squares on the samples.
// ---------------------------------------------------------------------------------------

/// Least-squares gains `k` of `F ≈ k₀ v_l + k₁ v_r` and their standard errors by the sandwich
/// (heteroscedasticity-consistent) estimator: `k̂ − k ≈ M⁻¹ (1/N) Σ x e`, `M = E[x xᵀ]`.
fn least_squares_gains(samples: &[(f64, f64, f64)]) -> [Estimate; 2] {
    let n = samples.len() as f64;
    let (mut m, mut rhs) = ([[0.0; 2]; 2], [0.0; 2]);
    for &(vl, vr, f) in samples {
        let x = [vl, vr];
        for i in 0..2 {
            rhs[i] += x[i] * f / n;
            for j in 0..2 {
                m[i][j] += x[i] * x[j] / n;
            }
        }
    }
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let inv = [
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ];
    let k = [
        inv[0][0] * rhs[0] + inv[0][1] * rhs[1],
        inv[1][0] * rhs[0] + inv[1][1] * rhs[1],
    ];
    let influence = |i: usize| {
        Estimate::mean_of(samples.iter().map(move |&(vl, vr, f)| {
            let e = f - k[0] * vl - k[1] * vr;
            (inv[i][0] * vl + inv[i][1] * vr) * e
        }))
    };
    [0, 1].map(|i| Estimate {
        value: k[i],
        se: influence(i).se,
    })
}

/// A memoryless motor, `z(u) = R δ(u)`: `F_l = R(v_l + sgn(v_l)|v_r|)`, its least-squares gains
/// on `(v_l, v_r)` are Stein's, `R(1 + (2/π)(σ_r/σ_l)√(1−ρ²))` and `R(2/π) asin ρ`.
#[test]
fn resistive_limit_gains_are_the_least_squares_fit() {
    let r = 1234.0;
    for (seed, (sl, sr, rho)) in (61u64..).zip([
        (0.09, 0.09, -0.09),
        (0.09, 0.05, 0.6),
        (0.4, 1.1, -0.8),
        (1.0, 1.0, 0.0),
    ]) {
        let samples: Vec<_> = correlated_pairs(seed, sl, sr, rho)
            .into_iter()
            .map(|(vl, vr)| (vl, vr, r * (vl + sgn(vl) * vr.abs())))
            .collect();
        let [kl, kr] = least_squares_gains(&samples);
        let [el, er] = resistive_gains(r, sl, sr, rho);
        let case = format!("σ_l {sl}, σ_r {sr}, ρ {rho:+.2}");
        kl.check(&format!("gain on v_l, {case}"), el, 3e-3 * r);
        kr.check(&format!("gain on v_r, {case}"), er, 3e-3 * r);
    }
}

// ---------------------------------------------------------------------------------------
// 7: the cavitation floor's expectations.
// ---------------------------------------------------------------------------------------

/// `P(Z ≤ z) = Φ(z)` and the shortfall `E[(Z − z)⁺] = φ(z) − z(1 − Φ(z))` of a standard
/// normal `Z` (the suction chambers' chance of being at the floor and the flow they lose
/// there), on both sides of the mean.
#[test]
fn normal_distribution_and_shortfall() {
    for (seed, z) in [(111u64, -1.3), (112, 0.0), (113, 0.7), (114, 2.2)] {
        let draws = correlated_pairs(seed, 1.0, 1.0, 0.0);
        let below = Estimate::mean_of(draws.iter().map(|p| f64::from(u8::from(p.0 <= z))));
        below.check(&format!("P(Z <= {z})"), normal_cdf(z), 1e-3);
        let excess = Estimate::mean_of(draws.iter().map(|p| (p.0 - z).max(0.0)));
        excess.check(&format!("E[(Z - {z})+]"), shortfall(z), 2e-3);
    }
}

// ---------------------------------------------------------------------------------------
// The model's outputs carry the same expectations.
// ---------------------------------------------------------------------------------------

/// The default design at a system pressure (10 MPa, pre-charges 6.7 MPa) whose suction
/// chambers stay far above the cavitation floor, so that the expectations below are those of
/// the rectifier alone (the floor's are tested in `hiirs_model::equivalent`'s unit tests).
fn far_from_the_floor() -> HiirsParams {
    HiirsParams {
        system_pressure: 1e7,
        hp_precharge_pressure: 6.7e6,
        lp_precharge_pressure: 6.7e6,
        ..HiirsParams::default()
    }
}

fn strut(stats: StrutStatistics, circuit: CircuitParams) -> EquivalentStrut {
    EquivalentStrut::new(&far_from_the_floor(), &circuit, &stats).unwrap()
}

fn statistics(sigma: f64, correlation: f64) -> StrutStatistics {
    StrutStatistics {
        velocity_variance: sigma * sigma,
        acceleration_variance: (60.0 * sigma).powi(2),
        correlation,
    }
}

/// The mean motor flow is `A_s E|v|` per strut, both struts on the shared motor: the
/// Monte Carlo `E|v|` times `2 A_s` within 5 standard errors.
#[test]
fn the_mean_motor_flow_is_the_mean_rectified_strut_flow() {
    let h = far_from_the_floor();
    let a_s = 0.5 * (h.piston_area() + h.annulus_area());
    let sigma = 0.09;
    let model = strut(statistics(sigma, 0.2), CircuitParams::default())
        .operating_point()
        .motor_flow
        / (2.0 * a_s);
    let v = correlated_pairs(71, sigma, 1.0, 0.0);
    let est = Estimate::mean_of(v.iter().map(|p| p.0.abs()));
    est.check("E|v| in the model's mean motor flow", model, 2e-3 * sigma);
}

/// Roll impedance near zero frequency, where the chamber paths are resistive and the strut's
/// impedance is `A_s` times the pressure difference's gain plus the paths' resistance.
fn roll_impedance(stats: StrutStatistics, circuit: CircuitParams) -> C64 {
    strut(stats, circuit).response(1e-3).0[1]
}

/// The cracking pressure's Coulomb gain: raising `p_c` by `Δp` raises the roll impedance by
/// `A_s · 2Δp · g` with `g = E[sgn(v)v]/E[v²]` (two valves per path), against the Monte Carlo.
#[test]
fn the_cracking_pressure_acts_with_the_coulomb_gain() {
    let h = far_from_the_floor();
    let a_s = 0.5 * (h.piston_area() + h.annulus_area());
    let sigma = 0.09;
    let dp = 2e4;
    let stats = statistics(sigma, 0.2);
    let at = |p: f64| {
        roll_impedance(
            stats,
            CircuitParams {
                cracking_pressure: p,
                ..CircuitParams::default()
            },
        )
    };
    let model = (at(3e4 + dp) - at(3e4)).re / (a_s * 2.0 * dp);
    let v = correlated_pairs(91, sigma, 1.0, 0.0);
    let abs = Estimate::mean_of(v.iter().map(|p| p.0.abs())).value;
    let square = Estimate::mean_of(v.iter().map(|p| p.0 * p.0)).value;
    let gain = abs / square;
    let spread = Estimate::mean_of(v.iter().map(|p| (p.0.abs() - gain * p.0 * p.0) / square));
    Estimate {
        value: gain,
        se: spread.se,
    }
    .check("Coulomb gain of the cracking pressure", model, 2e-3 / sigma);
}
