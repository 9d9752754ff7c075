//! The mean state the rectification pumps one circuit's manifolds to (docs/model.md §10,
//! "Mean pressures, accumulators, cavitation"): the suction chambers clipped at the
//! cavitation floor, the mean rectified flow they deliver, and the oil balance that sets the
//! mean manifold pressures.

use crate::gaussian;
use crate::{CircuitParams, HiirsParams, ModelError};

/// Gas volume of an accumulator of pre-charge `(pp, vp)` at absolute pressure `p`, capped at
/// `vp` (empty, separator on its stop).
fn gas_volume(pp: f64, vp: f64, gamma: f64, p: f64) -> f64 {
    if p <= pp {
        vp
    } else {
        vp * (pp / p).powf(1.0 / gamma)
    }
}

/// The suction chambers of one strut as the cavitation floor sees them (docs/model.md §10):
/// a chamber drawing from the LP manifold at mean pressure `p̄_L` has the pressure `p̄_L` less
/// its path's drop, Gaussian of RMS `σ_i`, and that drop grows with the flow it draws. Where
/// it would fall below the floor `p_v + p_c` (the vapour pressure, where the entrained air's
/// volume grows without bound, less the open valve's cracking pressure) the chamber's
/// pressure stays there and the rest of its stroke goes into gas: the flow it draws is
/// clipped at `z_i σ_q` (`z_i = (p̄_L − p_v − p_c)/σ_i`, `σ_q = A_i σ_v`), and the flow lost,
/// `σ_q E[(Z − z_i)⁺]`, is not delivered to the HP manifold either (the gas is recompressed
/// first on the return stroke).
#[derive(Debug, Clone, Copy)]
pub(super) struct Suction {
    /// `[A1, A2]`, m².
    pub(super) areas: [f64; 2],
    /// RMS strut velocity, m/s.
    pub(super) velocity_rms: f64,
    /// `[σ_1, σ_2]`, Pa (0: the chamber never reaches the floor).
    pub(super) pressure_rms: [f64; 2],
    /// `p_v + p_c`, Pa absolute.
    pub(super) floor: f64,
}

impl Suction {
    /// Each chamber's distance to the floor in standard deviations of its suction pressure at
    /// the LP mean `p_l` (infinite for a chamber that never reaches it).
    fn distance(&self, p_l: f64) -> [f64; 2] {
        self.pressure_rms.map(|s| {
            if s > 0.0 {
                (p_l - self.floor) / s
            } else {
                f64::INFINITY
            }
        })
    }

    /// The share of each chamber's mean stroke flow `A_i σ_v/√(2π)` it delivers:
    /// `1 − E[(Z − z_i)⁺]/φ(0)`.
    fn delivered_share(&self, p_l: f64) -> [f64; 2] {
        self.distance(p_l).map(|z| {
            if z.is_finite() {
                (1.0 - gaussian::shortfall(z) / gaussian::normal_pdf(0.0)).clamp(0.0, 1.0)
            } else {
                1.0
            }
        })
    }

    /// The mean rectified flow of one strut at the LP mean `p_l`,
    /// `Σ_i A_i r_i σ_v/√(2π)` (`A_s E|v|` when no chamber reaches the floor), m³/s.
    pub(super) fn mean_flow(&self, p_l: f64) -> f64 {
        let r = self.delivered_share(p_l);
        (self.areas[0] * r[0] + self.areas[1] * r[1])
            * self.velocity_rms
            * gaussian::normal_pdf(0.0)
    }
}

/// The mean state of one circuit's manifolds.
#[derive(Debug, Clone, Copy)]
pub(super) struct MeanState {
    /// Mean HP and LP pressures, Pa absolute.
    pub(super) pressure: [f64; 2],
    /// The accumulators' pre-charge pressures, Pa absolute.
    pub(super) precharge: [f64; 2],
    /// The gas law's compliance `V/(γ p)` at the mean pressure or, for an empty accumulator,
    /// at its pre-charge (where it starts to fill), m³/Pa.
    pub(super) gas_compliance: [f64; 2],
    /// Mean motor flow of the circuit, m³/s.
    pub(super) motor_flow: f64,
    /// The mean rectified flow over the one of chambers that never cavitate, times the mean
    /// pressure difference reached over the one the motor asks for, in `(0, 1]`.
    pub(super) saturation: f64,
}

/// The mean manifold pressures: `p_H − p_L = R_M Q̄` and the fluid volume conserved, the oil
/// the LP accumulator and manifold give up being what the HP side takes in (gas laws, the
/// manifolds' aerated fluid: the LP manifold's released air gives up oil as its pressure
/// falls towards the vapour pressure); then the accumulators' gas compliances there. The mean
/// rectified flow `Q̄` is that of the suction chambers clipped at the cavitation floor
/// ([`Suction`]), so it falls with `p̄_L`: the LP mean is the root of the volume balance
/// between `p_v` and `P`. A pure liquid (no entrained air) gives up no oil below the system
/// pressure but its liquid's; where even `p_v` does not balance it the pressure difference
/// saturates at what that floor allows (docs/model.md §10). `near`, the LP mean of a nearby
/// strut's operating point, only narrows the root's first bracket (the same root to the same
/// tolerance, in a few evaluations of the balance instead of some thirty).
pub(super) fn operating_point(
    h: &HiirsParams,
    c: &CircuitParams,
    sides: f64,
    suction: &Suction,
    motor_resistance: f64,
    near: Option<f64>,
) -> Result<MeanState, ModelError> {
    let p = h.system_pressure;
    let gamma = h.polytropic_index;
    let (hp, lp) = (
        (h.hp_precharge_pressure, sides * h.hp_precharge_volume),
        (h.lp_precharge_pressure, sides * h.lp_precharge_volume),
    );
    let volume = c.manifold_volume;
    let full_flow = sides * suction.mean_flow(f64::INFINITY);
    let flow = |pl: f64| sides * suction.mean_flow(pl);
    // Oil taken in at LP pressure `pl` and difference `d` (positive: the HP side gains more
    // than LP loses); it increases with both.
    // The terms at the system pressure, computed once for the root's evaluations.
    let (hp_full, lp_full) = (
        gas_volume(hp.0, hp.1, gamma, p),
        gas_volume(lp.0, lp.1, gamma, p),
    );
    let fluid_change = c.volume_change_from(h.bulk_modulus, p);
    let excess = |pl: f64, d: f64| {
        let ph = pl + d;
        let hp_in = hp_full - gas_volume(hp.0, hp.1, gamma, ph);
        let lp_in = lp_full - gas_volume(lp.0, lp.1, gamma, pl);
        hp_in + lp_in + volume * fluid_change(ph) + volume * fluid_change(pl)
    };
    let floor = c.vapour_pressure + 1e-9 * p;
    let balance = |pl: f64| excess(pl, motor_resistance * flow(pl));
    let tolerance = ROOT_TOLERANCE * (p - floor);
    let (pl, difference) = match bracket_increasing(balance, floor, p, near) {
        Bracket::Root(a, b) => {
            let pl = root_within(balance, a, b, tolerance);
            (pl, motor_resistance * flow(pl))
        }
        Bracket::AtUpper => (p, motor_resistance * flow(p)),
        Bracket::AboveLower => {
            let wanted = motor_resistance * flow(floor);
            (floor, root_increasing(|d| excess(floor, d), 0.0, wanted))
        }
    };
    let ph = pl + difference;
    if !(pl.is_finite() && ph.is_finite()) {
        return Err(ModelError::NonFinite {
            what: "mean manifold pressure",
            frequency_hz: 0.0,
        });
    }
    let motor_flow = difference / motor_resistance;
    let saturation = if full_flow > 0.0 {
        (motor_flow / full_flow).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let compliance = |(pp, vp): (f64, f64), pressure: f64| {
        let pressure = pressure.max(pp);
        gas_volume(pp, vp, gamma, pressure) / (gamma * pressure)
    };
    Ok(MeanState {
        pressure: [ph, pl],
        precharge: [hp.0, lp.0],
        gas_compliance: [compliance(hp, ph), compliance(lp, pl)],
        motor_flow,
        saturation,
    })
}

/// Relative tolerance (of the whole interval) of the roots of the oil balance.
const ROOT_TOLERANCE: f64 = 1e-12;

/// Where an increasing `f` changes sign in `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Bracket {
    /// Between these two points with their values, `f(a) ≤ 0 < f(b)`.
    Root((f64, f64), (f64, f64)),
    /// Nowhere: `f(lo) > 0`.
    AboveLower,
    /// Nowhere: `f(hi) ≤ 0`.
    AtUpper,
}

/// The sign change of an increasing `f` in `[lo, hi]`: from the ends, or, given a point
/// `near` it inside, from there outwards by steps growing fourfold from a thousandth of the
/// interval (a root that moved little since `near` is bracketed in two or three evaluations).
pub(super) fn bracket_increasing(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    near: Option<f64>,
) -> Bracket {
    let Some(x) = near.filter(|x| *x > lo && *x < hi) else {
        let f_lo = f(lo);
        if f_lo > 0.0 {
            return Bracket::AboveLower;
        }
        let f_hi = f(hi);
        if f_hi <= 0.0 {
            return Bracket::AtUpper;
        }
        return Bracket::Root((lo, f_lo), (hi, f_hi));
    };
    let start = (x, f(x));
    bracket_outwards(f, lo, hi, start, 1e-3 * (hi - lo))
}

/// The sign change of an increasing `f` in `[lo, hi]` outwards from `start = (x, f(x))`
/// (`x` inside), by steps growing fourfold from `step`.
pub(super) fn bracket_outwards(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    start: (f64, f64),
    mut step: f64,
) -> Bracket {
    let mut inner = start;
    loop {
        if inner.1 > 0.0 {
            let y = (inner.0 - step).max(lo);
            let outer = (y, f(y));
            if outer.1 <= 0.0 {
                return Bracket::Root(outer, inner);
            }
            if y == lo {
                return Bracket::AboveLower;
            }
            inner = outer;
        } else {
            let y = (inner.0 + step).min(hi);
            let outer = (y, f(y));
            if outer.1 > 0.0 {
                return Bracket::Root(inner, outer);
            }
            if y == hi {
                return Bracket::AtUpper;
            }
            inner = outer;
        }
        step *= 4.0;
    }
}

/// The root in `[lo, hi]` of an increasing `f` (the end nearer it when there is none), to
/// [`ROOT_TOLERANCE`] of the interval.
fn root_increasing(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let tolerance = ROOT_TOLERANCE * (hi - lo).abs().max(f64::MIN_POSITIVE);
    match bracket_increasing(&f, lo, hi, None) {
        Bracket::Root(a, b) => root_within(f, a, b, tolerance),
        Bracket::AboveLower => lo,
        Bracket::AtUpper => hi,
    }
}

/// The root of an increasing `f` between `a` and `b` (`f(a) ≤ 0 < f(b)`, values given) to
/// `tolerance`, by the Illinois variant of regula falsi (Dowell & Jarratt, BIT 11, 1971): the
/// bracket is kept as bisection keeps it, and an end retained twice has its value halved,
/// which makes the convergence superlinear (order 1.44): about 30 evaluations of the oil
/// balance across `[p_v, P]` where bisection needs 40.
pub(super) fn root_within(
    mut f: impl FnMut(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
    tolerance: f64,
) -> f64 {
    // Which end the last step moved: -1 the lower, 1 the upper.
    let mut moved = 0;
    for _ in 0..200 {
        if b - a <= tolerance {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let fc = f(c);
        if fc > 0.0 {
            (b, fb) = (c, fc);
            if moved == 1 {
                fa *= 0.5;
            }
            moved = 1;
        } else {
            (a, fa) = (c, fc);
            if moved == -1 {
                fb *= 0.5;
            }
            moved = -1;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::{bracket_increasing, root_increasing, root_within, Bracket, Suction};
    use crate::gaussian;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn the_root_finder_brackets_smooth_kinked_and_rootless_functions() {
        // A smooth root, a kink at the root's side (a gas law's cap), a root at an end, and no
        // root: the end nearer it.
        let cube = root_increasing(|x| x * x * x - 2.0, 0.0, 2.0);
        assert!((cube - 2f64.cbrt()).abs() < 1e-11, "{cube}");
        let kinked = root_increasing(
            |x| {
                if x < 0.3 {
                    x - 0.3
                } else {
                    50.0 * (x - 0.3) - 0.1
                }
            },
            0.0,
            1.0,
        );
        assert!((kinked - 0.302).abs() < 1e-11, "{kinked}");
        assert!(root_increasing(|x| x, 0.0, 1.0).abs() < 1e-11);
        assert_eq!(root_increasing(|x| x + 1.0, 0.0, 1.0), 0.0);
        assert_eq!(root_increasing(|x| x - 5.0, 0.0, 1.0), 1.0);
        // A steep exponential, where plain regula falsi keeps one end for ever.
        let steep = root_increasing(|x| (40.0 * x).exp() - 2.0, 0.0, 1.0);
        assert!((steep - 2f64.ln() / 40.0).abs() < 1e-11, "{steep}");
    }

    /// A root sought from a point near it is the root sought from the ends, to the same
    /// tolerance, in fewer evaluations when the point is near; from any point inside, on
    /// either side; and with no root, the same end.
    #[test]
    fn a_root_sought_near_a_point_is_the_root_from_the_ends() {
        let (lo, hi) = (1e3, 1.5e6);
        let root_at = 6.1e5;
        let count = std::cell::Cell::new(0);
        let f = |x: f64| {
            count.set(count.get() + 1);
            (x / root_at).ln() + 1e-7 * (x - root_at)
        };
        let tolerance = 1e-12 * (hi - lo);
        let solve = |near: Option<f64>| {
            count.set(0);
            let x = match bracket_increasing(f, lo, hi, near) {
                Bracket::Root(a, b) => root_within(f, a, b, tolerance),
                other => panic!("no bracket: {other:?}"),
            };
            (x, count.get())
        };
        let (from_ends, spent) = solve(None);
        assert!((from_ends - root_at).abs() <= tolerance, "{from_ends}");
        for near in [6.0e5, 6.2e5, 6.1e5 * (1.0 + 1e-6), 2e3, 1.4e6] {
            let (x, evaluations) = solve(Some(near));
            assert!(
                (x - from_ends).abs() <= tolerance,
                "from {near}: {x} against {from_ends}"
            );
            if (near - root_at).abs() < 2e4 {
                assert!(
                    evaluations < spent,
                    "from {near}: {evaluations} against {spent}"
                );
            }
        }
        for (shift, end) in [(-1e7, Bracket::AboveLower), (1e7, Bracket::AtUpper)] {
            let g = |x: f64| x - shift;
            assert_eq!(bracket_increasing(g, lo, hi, None), end);
            assert_eq!(bracket_increasing(g, lo, hi, Some(7e5)), end);
        }
    }

    /// The mean flow of a strut whose suction chambers are clipped at the floor, against a
    /// seeded Monte Carlo of the mechanism it stands for: a Gaussian strut velocity `v`; the
    /// piston chamber draws `A1|v|` on extension, the annulus `A2 v` on compression, each at
    /// the pressure `p̄_L − k_i q_i` (`k_i = σ_i/(A_i σ_v)`, so that the drop has the RMS `σ_i`
    /// on the drawing half); below the floor the chamber draws no more than the floor
    /// allows, `(p̄_L − floor)/k_i`, and delivers on the return stroke what it drew. Within
    /// 5 standard errors (10⁶ draws), on both sides of the floor and far from it.
    #[test]
    fn clipped_suction_flow_against_monte_carlo() {
        let (a1, a2, sigma_v) = (1.2e-3, 0.9e-3, 0.15);
        let suction = Suction {
            areas: [a1, a2],
            velocity_rms: sigma_v,
            pressure_rms: [4e5, 3e5],
            floor: 3.1e4,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(2027);
        let draws: Vec<f64> = (0..1_000_000)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut rng);
                sigma_v * z
            })
            .collect();
        for p_l in [1.5e6, 5e5, 2e5, 4e4, 2e4] {
            let drawn = |v: f64| {
                let mut total = 0.0;
                for (i, q) in [(0, a1 * (-v).max(0.0)), (1, a2 * v.max(0.0))] {
                    let k = suction.pressure_rms[i] / (suction.areas[i] * sigma_v);
                    total += q.min(((p_l - suction.floor) / k).max(0.0));
                }
                total
            };
            let n = draws.len() as f64;
            let mean = draws.iter().map(|&v| drawn(v)).sum::<f64>() / n;
            let var = draws
                .iter()
                .map(|&v| (drawn(v) - mean).powi(2))
                .sum::<f64>()
                / (n - 1.0);
            let se = (var / n).sqrt();
            let model = suction.mean_flow(p_l);
            println!("p_L {p_l}: MC {mean:.4e} ± {se:.1e}, model {model:.4e}");
            assert!(
                (model - mean).abs() <= 5.0 * se,
                "p_L {p_l}: model {model} against the Monte Carlo {mean} ± {se}"
            );
            assert!(se < 2e-3 * (a1 + a2) * sigma_v);
        }
        // Far above the floor, the rectified flow of §10: A_s E|v|.
        let full = 0.5 * (a1 + a2) * gaussian::mean_abs(sigma_v);
        assert!((suction.mean_flow(f64::INFINITY) - full).abs() <= 1e-12 * full);
    }
}
