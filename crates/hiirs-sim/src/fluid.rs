//! The working fluid of the nonlinear model: liquid with entrained air, whose effective bulk
//! modulus falls with pressure, and a smooth floor at the vapour pressure (`docs/nonlinear.md`,
//! "Cavitation and aeration").
//!
//! The compliance of a unit volume of mixture at absolute pressure `p` is the liquid's plus
//! that of the free gas (the series form of the effective bulk modulus, Merritt 1967 §2.5;
//! reviewed by Gholizadeh, Burton & Schoenau, Int. J. Fluid Power 12(3), 2011):
//!
//! `1/β_e(p) = 1/β + (α/n) a^{1/n} q^{−1−1/n}`, `q = p − p_v`, `a = p_atm − p_v`,
//!
//! where `α` is the free gas volume per unit volume at atmospheric pressure and `n` the
//! polytropic index of the gas. The gas in a cavity is air at the partial pressure `p − p_v`
//! over vapour at `p_v`, so its volume `α (a/q)^{1/n}` grows without bound as `p → p_v`: a
//! chamber pulled towards the vapour pressure fills with air and vapour and its pressure
//! approaches `p_v` from above without reaching it. To first order in the free-gas fraction
//! this is the mixture bulk modulus of Simscape's isothermal-liquid and hydraulic-fluid models
//! (`E = E_l (1 + α(p_a/p)^{1/n}) / (1 + α p_a^{1/n} E_l /(n p^{(n+1)/n}))`, with `p_v = 0`).
//! It is smooth (C^∞) for `p > p_v`; with `α = 0` it is the constant-`β` liquid of the
//! linear model exactly.
//!
//! A node of volume `V` (changing at `V̇`) with net inflow `ΣQ` obeys the oil-conserving law
//! `π̇ = [ΣQ − V̇ (1 + C(π))] β_e / V` (`π = p − P` gauge), `C(π) = ∫₀^π ds/β_e` the oil's
//! relative density change from `P`: the model's flows are volume flows, and with this law
//! each node's oil `V (1 + C(π))` changes by exactly its net inflow, so the circuit's oil is
//! conserved. For `α = 0` it is the pure liquid's `π̇ = (β/V)(ΣQ − V̇) − πV̇/V`. Its stored
//! energy `V e(π)`, `e(π) = ∫₀^π s/β_e ds`, changes by `π(ΣQ − V̇) − V̇ (π C(π) − e(π))`: the
//! last term, the compression energy the volume flows carry, is second order in `π/β_e` and
//! is booked with the dissipation ([`Fluid::carried_energy`]). (The law `[ΣQ − V̇ (1 +
//! e(π)/π)] β_e / V`, whose stored energy is exact, loses `V̇ (C(π) − e(π)/π)` of oil: a
//! pumping chamber's pressure and volume rate have opposite signs on both strokes, so the
//! loss never reverses and drains the circuit over minutes, docs/nonlinear.md.)

use serde::{Deserialize, Serialize};

/// Fluid parameters (config keys `simulation.air_fraction`, `simulation.vapour_pressure`,
/// `simulation.atmospheric_pressure`, `simulation.air_polytropic_index`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FluidParams {
    /// Free (entrained) air volume per unit fluid volume at atmospheric pressure, `α`.
    pub air_fraction: f64,
    /// Vapour pressure `p_v`, Pa absolute.
    pub vapour_pressure: f64,
    /// Atmospheric pressure `p_atm`, Pa absolute.
    pub atmospheric_pressure: f64,
    /// Polytropic index `n` of the entrained air.
    pub polytropic_index: f64,
}

/// The fluid's law, evaluated at a gauge pressure `π` about the reference (system) pressure
/// `P` in which the model's pressure states are written.
#[derive(Debug, Clone, Copy)]
pub struct Fluid {
    beta: f64,
    /// `1/β`, 1/Pa.
    liquid: f64,
    /// `1/Q0`, 1/Pa.
    inv_q0: f64,
    /// `(α/n) a^{1/n}`, Pa^{1/n}; 0 for a pure liquid.
    gas: f64,
    /// `1/n`.
    m: f64,
    /// `Q0 = P − p_v`, Pa.
    q0: f64,
    /// `gas · Q0^{−1−1/n}`: the gas compliance at `π = 0`, 1/Pa.
    c0: f64,
    vapour: f64,
    /// Coefficients `c_j/(j+2)` of the series of `f(x)` (see `compliance_and_energy`).
    series: [f64; SERIES_TERMS],
}

/// Below this `|x| = |π/Q0|` the gas energy is summed as a series (the closed form cancels).
const SERIES_LIMIT: f64 = 0.05;
const SERIES_TERMS: usize = 14;

/// Isothermal air (`n = 1`): below this `|z| = |x/(2 + x)|` (`−1/2 ≤ x ≤ 1`, most of what a
/// chamber sees on the road) the gas energy is the series in `z` of
/// `isothermal_energy`, without a logarithm.
const ATANH_LIMIT: f64 = 1.0 / 3.0;
/// `1/(2k + 1)`, `k = 1..=16`: the series `S(w) = Σ w^{k−1}/(2k + 1)` of
/// `atanh z = z + z³ S(z²)`, whose first neglected term is below `1e-17` of the energy for
/// `|z| ≤ 1/3`.
const ATANH_SERIES: [f64; 16] = {
    let mut c = [0.0; 16];
    let mut k = 0;
    while k < 16 {
        c[k] = 1.0 / (2 * k + 3) as f64;
        k += 1;
    }
    c
};

impl Fluid {
    /// The fluid of liquid bulk modulus `beta` (Pa) about the absolute pressure `reference`
    /// (Pa, > `p_v`). Parameters are assumed validated.
    pub fn new(beta: f64, reference: f64, p: &FluidParams) -> Self {
        let m = 1.0 / p.polytropic_index;
        let a = p.atmospheric_pressure - p.vapour_pressure;
        let gas = p.air_fraction * m * a.powf(m);
        let q0 = reference - p.vapour_pressure;
        // (1+t)^{−1−m} = Σ c_j t^j  ⇒  ∫₀^x t(1+t)^{−1−m} dt / x = Σ c_j x^{j+1}/(j+2).
        let mut series = [0.0; SERIES_TERMS];
        let mut c = 1.0;
        for (j, s) in series.iter_mut().enumerate() {
            *s = c / (j as f64 + 2.0);
            c *= (-1.0 - m - j as f64) / (j as f64 + 1.0);
        }
        Fluid {
            beta,
            liquid: 1.0 / beta,
            inv_q0: 1.0 / q0,
            gas,
            m,
            q0,
            c0: gas * q0.powf(-1.0 - m),
            vapour: p.vapour_pressure,
            series,
        }
    }

    /// Vapour pressure, Pa absolute.
    pub fn vapour_pressure(&self) -> f64 {
        self.vapour
    }

    /// `(1 + x)^{−1−1/n}` (the gas compliance relative to its value at `π = 0`).
    #[inline]
    fn relative_gas_compliance(&self, x: f64) -> f64 {
        let u = 1.0 + x;
        if self.m == 1.0 {
            1.0 / (u * u)
        } else {
            u.powf(-1.0 - self.m)
        }
    }

    /// Compliance `1/β_e` at gauge pressure `π`, 1/Pa (NaN at or below the vapour pressure
    /// when there is air: the state is outside the fluid's domain).
    #[inline]
    pub fn compliance(&self, pi: f64) -> f64 {
        if self.gas == 0.0 {
            return self.liquid;
        }
        let x = pi * self.inv_q0;
        if x <= -1.0 {
            return f64::NAN;
        }
        self.liquid + self.c0 * self.relative_gas_compliance(x)
    }

    /// `e(π)/π`, with `e(π) = ∫₀^π s/β_e ds` the stored energy per unit volume, Pa/Pa.
    #[inline]
    pub fn energy_over_pressure(&self, pi: f64) -> f64 {
        self.compliance_and_energy(pi).1
    }

    /// `(1/β_e(π), e(π)/π)` at once (the stored energy, and the energy the chambers' volume
    /// flows carry): for isothermal air (`n = 1`, the default) from one division
    /// and, for `x < −1/2` or `x > 1` only, one logarithm (`isothermal_energy`); else from
    /// one logarithm and one exponential. With `x = π/Q0` and
    /// `r = (1+x)^{−1/n}` the gas compliance is `r/(1+x)` relative to its value at `π = 0`,
    /// and the gas energy `gas Q0^{1−1/n} x f(x)` with `f(x) = ∫₀^x t (1+t)^{−1−1/n} dt / x`:
    /// in closed form `{[(1+x) r − 1]/(1 − 1/n) + (r − 1)/(1/n)}/x`, or, below
    /// `|x| = 0.05` where that cancels, its series.
    #[inline]
    pub fn compliance_and_energy(&self, pi: f64) -> (f64, f64) {
        if self.gas == 0.0 {
            return (self.liquid, pi / (2.0 * self.beta));
        }
        let liquid = pi * (0.5 * self.liquid);
        let x = pi * self.inv_q0;
        if x <= -1.0 {
            return (f64::NAN, f64::NAN);
        }
        if self.m == 1.0 {
            let (r, energy) = isothermal_energy(x);
            return (
                self.liquid + self.c0 * (r * r),
                liquid + self.c0 * self.q0 * energy,
            );
        }
        let (m, u) = (self.m, 1.0 + x);
        let l = x.ln_1p();
        let r = (-m * l).exp();
        let energy = if x.abs() < SERIES_LIMIT {
            x * self.series.iter().rev().fold(0.0, |acc, c| acc * x + c)
        } else if (1.0 - m).abs() < 1e-12 {
            (l + (r - 1.0) / m) / x
        } else {
            ((u * r - 1.0) / (1.0 - m) + (r - 1.0) / m) / x
        };
        (
            self.liquid + self.c0 * r / u,
            liquid + self.c0 * self.q0 * energy,
        )
    }

    /// Stored energy per unit volume `e(π)`, J/m³.
    pub fn energy_density(&self, pi: f64) -> f64 {
        pi * self.energy_over_pressure(pi)
    }

    /// `C(π) = ∫₀^π ds/β_e`, the relative change of the oil's density from `P` to `P + π`
    /// (NaN at or below the vapour pressure when there is air): the liquid's `π/β` and the
    /// gas's `c0 Q0 (1 − (1+x)^{−1/n})·n`, `x = π/Q0` (isothermal air: `c0 Q0 x/(1+x)`).
    #[inline]
    pub fn density_change(&self, pi: f64) -> f64 {
        if self.gas == 0.0 {
            return pi * self.liquid;
        }
        let x = pi * self.inv_q0;
        if x <= -1.0 {
            return f64::NAN;
        }
        let gas = if self.m == 1.0 {
            x / (1.0 + x)
        } else {
            // `1 − (1+x)^{−1/n}` without the cancellation near `x = 0`.
            -(-self.m * x.ln_1p()).exp_m1() / self.m
        };
        pi * self.liquid + self.c0 * self.q0 * gas
    }

    /// The compression energy per unit volume change that the volume flows carry out of a
    /// node at `π`, `π C(π) − e(π)`, J/m³ (module docs): `V̇` times it is booked with the
    /// dissipation, so that the energy balance closes.
    #[inline]
    pub fn carried_energy(&self, pi: f64) -> f64 {
        pi * self.density_change(pi) - self.energy_density(pi)
    }

    /// `dπ/dt` of a node of volume `volume` changing at `volume_rate` with net inflow
    /// `inflow` (oil-conserving: `d(V (1 + C(π)))/dt = ΣQ` exactly).
    #[inline]
    pub fn pressure_rate(&self, pi: f64, volume: f64, volume_rate: f64, inflow: f64) -> f64 {
        if self.gas == 0.0 {
            // The pure liquid: constant `β`, no floor (the law written without the gas term,
            // so that `α = 0` is that law bit for bit).
            return self.beta / volume * (inflow - volume_rate) - pi * volume_rate / volume;
        }
        // Fixed volumes (nodes, manifolds) skip the volume-change term; with isothermal air
        // `1/β_e = 1/β + c0/u²`, so `ΣQ/(V/β_e) = ΣQ u²/(V (u²/β + c0))` with one division.
        if volume_rate == 0.0 {
            let x = pi * self.inv_q0;
            if self.m != 1.0 || x <= -1.0 {
                return inflow / (volume * self.compliance(pi));
            }
            let u2 = (1.0 + x) * (1.0 + x);
            return inflow * u2 / (volume * (u2 * self.liquid + self.c0));
        }
        let content = 1.0 + self.density_change(pi);
        (inflow - volume_rate * content) / (volume * self.compliance(pi))
    }

    /// [`Fluid::pressure_rate`] of `K` nodes of changing volume (the chambers).
    #[inline]
    pub fn pressure_rates<const K: usize>(
        &self,
        pi: [f64; K],
        volume: [f64; K],
        volume_rate: [f64; K],
        inflow: [f64; K],
    ) -> [f64; K] {
        std::array::from_fn(|n| self.pressure_rate(pi[n], volume[n], volume_rate[n], inflow[n]))
    }

    /// [`Fluid::pressure_rate`] of `K` nodes of the fixed volume `volume` (rectifier nodes,
    /// manifolds), bit for bit: isothermal air's one-division law computed side by side, the
    /// nodes at or below the vapour floor (and other fluids) one by one.
    #[inline]
    pub fn fixed_volume_rates<const K: usize>(
        &self,
        pi: [f64; K],
        volume: f64,
        inflow: [f64; K],
    ) -> [f64; K] {
        let mut out = [0.0; K];
        let mut slow = [true; K];
        if self.gas != 0.0 && self.m == 1.0 {
            for i in 0..K {
                let x = pi[i] * self.inv_q0;
                let u2 = (1.0 + x) * (1.0 + x);
                out[i] = inflow[i] * u2 / (volume * (u2 * self.liquid + self.c0));
                slow[i] = x <= -1.0;
            }
        }
        for i in 0..K {
            if slow[i] {
                out[i] = self.pressure_rate(pi[i], volume, 0.0, inflow[i]);
            }
        }
        out
    }
}

/// `(1/(1+x), f(x))` for isothermal air, `f(x) = ∫₀^x t (1+t)^{−2} dt / x
/// = [ln(1+x) − x/(1+x)]/x`, from one division. With `z = x/(2+x)` (so `ln(1+x) = 2 atanh z`,
/// `1 − z = 2/(2+x)`, `1/(1+z) = (1 + 1/(1+x))/2`) the closed form is, without cancellation,
/// `f = z/(2+x) · [1 + 1/(1+x) + 2z S(z²)]`, `atanh z = z + z³ S(z²)`, summed for
/// `|z| ≤ 1/3`; beyond, the closed form with `ln(1+x) = ln u + (x − (u − 1))/u`
/// (`u = fl(1+x)`: the logarithm of the rounded sum corrected to first order, which is exact
/// to rounding since the correction is below an ulp).
#[inline]
fn isothermal_energy(x: f64) -> (f64, f64) {
    let (r, h, z) = isothermal_parts(x);
    if z.abs() <= ATANH_LIMIT {
        (r, series_energy(r, h, z))
    } else {
        (r, logarithmic_energy(x, r))
    }
}

/// `r = 1/(1+x)`, `h = 1/(2+x)` and `z = x/(2+x)` of `isothermal_energy`, from one division.
#[inline(always)]
fn isothermal_parts(x: f64) -> (f64, f64, f64) {
    let (u, v) = (1.0 + x, 2.0 + x);
    let d = 1.0 / (u * v);
    let (r, h) = (v * d, u * d);
    (r, h, x * h)
}

/// `f(x)` of `isothermal_energy` down the `atanh` series, `|z| ≤ 1/3`.
#[inline(always)]
fn series_energy(r: f64, h: f64, z: f64) -> f64 {
    h * z * (1.0 + r + 2.0 * z * atanh_series(z * z))
}

/// `f(x)` of `isothermal_energy` beyond the series (`r = 1/(1+x)` as computed there): the
/// closed form with `ln(1+x) = ln u + (x − (u − 1))/u`, `u = fl(1+x)`.
#[inline]
fn logarithmic_energy(x: f64, r: f64) -> f64 {
    let u = 1.0 + x;
    let l = u.ln() + (x - (u - 1.0)) * r;
    (l - x * r) / x
}

/// `S(w) = Σ_{k=1}^{16} w^{k−1}/(2k+1)` by Estrin's scheme (four independent pairs, then
/// their combinations in `w²`, `w⁴`, `w⁸`).
#[inline]
fn atanh_series(w: f64) -> f64 {
    let c = ATANH_SERIES;
    let w2 = w * w;
    let w4 = w2 * w2;
    let w8 = w4 * w4;
    let p = |i: usize| c[i] + w * c[i + 1];
    let q = |i: usize| p(i) + w2 * p(i + 2);
    let o = |i: usize| q(i) + w4 * q(i + 4);
    o(0) + w8 * o(8)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn air(alpha: f64, n: f64) -> Fluid {
        Fluid::new(
            3e8,
            1.5e6,
            &FluidParams {
                air_fraction: alpha,
                vapour_pressure: 1e3,
                atmospheric_pressure: 101_325.0,
                polytropic_index: n,
            },
        )
    }

    /// `e' = π/β_e`: the stored energy is the integral of the compliance (checked by central
    /// differences, on both sides of the series/closed-form switch and deep in suction).
    #[test]
    fn energy_is_the_integral_of_the_compliance() {
        for n in [1.0, 1.2, 1.4] {
            let f = air(0.005, n);
            for pi in [-1.49e6f64, -1.2e6, -8e4, -7.4e4, -1e3, 0.5, 7.6e4, 2e6] {
                let h = 1e-6 * (1.0 + pi.abs());
                let de = (f.energy_density(pi + h) - f.energy_density(pi - h)) / (2.0 * h);
                let want = pi * f.compliance(pi);
                assert!(
                    (de - want).abs() <= 1e-6 * want.abs() + 1e-18,
                    "n {n} π {pi}: {de} vs {want}"
                );
            }
        }
    }

    /// The gas term's compliance is `α/(n p)` times the gas volume fraction at `p` — the
    /// polytropic gas law — and the mixture is the pure liquid with `α = 0`.
    #[test]
    fn compliance_is_the_gas_law_plus_the_liquid() {
        let f = air(0.005, 1.4);
        let p = 4e5;
        let q: f64 = p - 1e3;
        let volume_fraction = 0.005 * ((101_325.0f64 - 1e3) / q).powf(1.0 / 1.4);
        let want = 1.0 / 3e8 + volume_fraction / (1.4 * q);
        assert!((f.compliance(p - 1.5e6) / want - 1.0).abs() < 1e-12);
        let liquid = air(0.0, 1.0);
        assert_eq!(liquid.compliance(-2e6), 1.0 / 3e8);
        assert_eq!(liquid.energy_density(1e6), 1e12 / 6e8);
    }

    /// Without air the node law is the pure liquid's `(β/V)(ΣQ − V̇) − πV̇/V`, bit for bit.
    #[test]
    fn pure_liquid_is_the_linear_law() {
        let f = air(0.0, 1.0);
        let (beta, v, dv, q) = (3e8, 7.3e-4, -2e-5, 1e-4);
        for pi in [-2e6, 0.0, 3e5] {
            let law = beta / v * (q - dv) - pi * dv / v;
            assert_eq!(f.pressure_rate(pi, v, dv, q), law);
        }
    }

    /// The node law conserves the oil: `d(V (1 + C(π)))/dt = V̇ (1 + C) + V C'(π) π̇` is the
    /// net inflow, with `C' = 1/β_e` (checked by central differences of `C`) — for the pure
    /// liquid, isothermal and polytropic air, in suction and above `P`.
    #[test]
    fn the_node_law_conserves_the_oil() {
        for f in [air(0.0, 1.0), air(0.005, 1.0), air(0.005, 1.4)] {
            for pi in [-1.49e6f64, -1.2e6, -8e4, 0.0, 7.6e4, 2e6] {
                let (v, dv, q) = (7.3e-4, -2e-5, 1e-4);
                let h = 1e-6 * (1.0 + pi.abs());
                let dc = (f.density_change(pi + h) - f.density_change(pi - h)) / (2.0 * h);
                assert!(
                    (dc * f.compliance(pi).recip() - 1.0).abs() < 1e-6,
                    "C' at {pi}: {dc} vs {}",
                    f.compliance(pi)
                );
                let rate = f.pressure_rate(pi, v, dv, q);
                let d_oil = dv * (1.0 + f.density_change(pi)) + v * f.compliance(pi) * rate;
                assert!((d_oil - q).abs() < 1e-12 * q, "π {pi}: {d_oil} vs {q}");
            }
        }
    }

    /// The stored energy changes by `π(ΣQ − V̇)` less the carried compression energy
    /// `V̇ (π C − e)` ([`Fluid::carried_energy`]): the energy balance's bookkeeping.
    #[test]
    fn the_stored_energy_changes_by_the_work_less_the_carried_energy() {
        for f in [air(0.0, 1.0), air(0.005, 1.0), air(0.005, 1.4)] {
            for pi in [-1.2e6f64, -8e4, 7.6e4, 2e6] {
                let (v, dv, q) = (7.3e-4, -2e-5, 1e-4);
                let rate = f.pressure_rate(pi, v, dv, q);
                let de = dv * f.energy_density(pi) + v * pi * f.compliance(pi) * rate;
                let want = pi * (q - dv) - dv * f.carried_energy(pi);
                assert!(
                    (de - want).abs() < 1e-9 * (pi * q).abs(),
                    "π {pi}: {de} vs {want}"
                );
            }
        }
    }

    /// The joint evaluation's compliance is [`Fluid::compliance`]'s (a `pow` there, `r/(1+x)`
    /// here), to rounding, on both sides of the series/closed-form switch, for isothermal and
    /// polytropic air, and NaN below the floor. (Its energy is checked against the
    /// compliance by `energy_is_the_integral_of_the_compliance`.)
    #[test]
    fn the_joint_compliance_is_the_compliance() {
        for n in [1.0, 1.0 + 1e-13, 1.2, 1.4] {
            let f = air(0.005, n);
            for pi in [
                -1.49e6f64, -1.2e6, -8e4, -7.4e4, -1e3, 0.0, 0.5, 7.4e4, 7.6e4, 2e6,
            ] {
                let (c, _) = f.compliance_and_energy(pi);
                let want = f.compliance(pi);
                assert!(
                    (c / want - 1.0).abs() < 1e-13,
                    "n {n} π {pi}: {c} vs {want}"
                );
            }
            assert!(f.compliance_and_energy(-1.5e6).0.is_nan());
        }
        let liquid = air(0.0, 1.0);
        assert_eq!(liquid.compliance_and_energy(3e5), (1.0 / 3e8, 3e5 / 6e8));
    }

    /// `f(x) = [ln(1+x) − x/(1+x)]/x` to ~1 ulp: its Taylor series `Σ (−1)^j (j+1)/(j+2)
    /// x^{j+1}` for `|x| ≤ 0.85` (400 terms), else the closed form (which cancels by at most
    /// a factor 4 there).
    fn reference_energy(x: f64) -> f64 {
        if x.abs() <= 0.85 {
            let mut acc = 0.0;
            for j in (0..400).rev() {
                let c = if j % 2 == 0 { 1.0 } else { -1.0 } * (j as f64 + 1.0) / (j as f64 + 2.0);
                acc = acc * x + c;
            }
            acc * x
        } else {
            (x.ln_1p() - x / (1.0 + x)) / x
        }
    }

    /// Isothermal air's energy without a logarithm (the `atanh` series for `−1/2 ≤ x ≤ 1`,
    /// the corrected `ln` beyond) is the original closed form and series to `1.5e-15`, and its
    /// `1/(1+x)` squared is the compliance's `1/(1+x)²`, from the floor to `x = 4`, densely
    /// and a few ulps either side of the switches.
    #[test]
    fn isothermal_energy_is_the_closed_form() {
        let mut xs: Vec<f64> = (1..=5000).map(|i| -1.0 + i as f64 * 1e-3).collect();
        for edge in [-0.5f64, 1.0] {
            let (mut up, mut down) = (edge, edge);
            for _ in 0..4 {
                up = f64::from_bits(up.to_bits() + 1);
                down = f64::from_bits(down.to_bits() - 1);
                xs.extend([up, down]);
            }
        }
        xs.extend([1e-300, -1e-300, 1e-12, -1e-9, 0.049, -0.051, -0.999999]);
        let mut worst = (0.0f64, 0.0);
        for x in xs {
            let (r, f) = isothermal_energy(x);
            let want = reference_energy(x);
            let err = (f / want - 1.0).abs();
            if err > worst.0 {
                worst = (err, x);
            }
            let u = 1.0 + x;
            assert!((r * r * (u * u) - 1.0).abs() < 1e-15, "x {x}: r {r}");
        }
        assert!(worst.0 < 1.5e-15, "worst {:e} at x = {}", worst.0, worst.1);
    }

    /// The nodes side by side are [`Fluid::pressure_rate`] node by node, bit for bit: across
    /// the `atanh` series' switch at `|z| = 1/3` (`x = −1/2`, `x = 1`), at rest (`V̇ = ±0`),
    /// at and below the vapour floor, for a pure liquid and for polytropic air.
    #[test]
    fn nodes_side_by_side_are_the_node_law() {
        let q0 = 1.5e6 - 1e3;
        let mut xs: Vec<f64> = (0..200).map(|i| -1.2 + i as f64 * 0.027).collect();
        xs.extend([-1.0, -0.9999, 0.0, 1e-9]);
        xs.extend((1..=64).flat_map(|k| [1.0 + k as f64 * 1e-3, -0.5 - k as f64 * 1e-3]));
        for edge in [-0.5f64, 1.0] {
            let (mut up, mut down) = (edge, edge);
            for _ in 0..3 {
                up = f64::from_bits(up.to_bits() + 1);
                down = f64::from_bits(down.to_bits() - 1);
                xs.extend([up, down]);
            }
        }
        let pis: Vec<f64> = xs.iter().map(|x| x * q0).collect();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for f in [air(0.005, 1.0), air(0.0, 1.0), air(0.005, 1.4)] {
            for (n, pi) in pis.chunks(4).filter(|c| c.len() == 4).enumerate() {
                let pi = [pi[0], pi[1], pi[2], pi[3]];
                let volume = [7.3e-4, 7.1e-4, 6.9e-4, 7.5e-4];
                let mut rate = [-2e-5, 3e-5, 1e-6, 0.0];
                rate.rotate_left(n % 4);
                let inflow = [1e-4, -3e-4, 2e-5, 0.0];
                let got = f.pressure_rates(pi, volume, rate, inflow);
                let want: Vec<f64> = (0..4)
                    .map(|i| f.pressure_rate(pi[i], volume[i], rate[i], inflow[i]))
                    .collect();
                assert_eq!(bits(&got), bits(&want), "π {pi:?}");
                let got = f.fixed_volume_rates(pi, 2e-5, inflow);
                let want: Vec<f64> = (0..4)
                    .map(|i| f.pressure_rate(pi[i], 2e-5, 0.0, inflow[i]))
                    .collect();
                assert_eq!(bits(&got), bits(&want), "π {pi:?}");
            }
        }
    }

    /// Pulled towards the vapour pressure the mixture's bulk modulus vanishes (the floor), and
    /// below it the state is outside the domain.
    #[test]
    fn bulk_modulus_vanishes_at_the_vapour_pressure() {
        let f = air(0.005, 1.0);
        let near = 1e3 + 1.0 - 1.5e6;
        assert!(1.0 / f.compliance(near) < 10.0);
        assert!(f.compliance(1e3 - 1.5e6 - 1.0).is_nan());
    }
}
