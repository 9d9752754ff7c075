//! The accumulators' polytropic gas law `p(V) = P_p (V_p/V)^γ` (module docs of
//! [`crate::model`]; docs/model.md §4), evaluated without a `pow` where the gas volume stays: a
//! table of `p` at nodes `v_i` a 32nd of the equilibrium volume `V_e` apart over
//! `[V_e/2, 5V_e/2]`, and about the nearest node `p(V) = p(v_i) (1 + e)^{−γ}`,
//! `e = (V − v_i)/v_i`, `|e| ≤ 1/32`, by its binomial series to degree 11 (the first
//! neglected term below `1e-17`). Outside the table, `powf`.

/// Table nodes per equilibrium volume.
const NODES_PER_VOLUME: f64 = 32.0;
/// Number of nodes: `[V_e/2, 5V_e/2]`.
const NODES: usize = 65;
/// Degree of the binomial series.
const DEGREE: usize = 11;

/// `p(V) = P_p (V_p/V)^γ`, tabulated about the equilibrium volume.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GasLaw {
    precharge_pressure: f64,
    precharge_volume: f64,
    gamma: f64,
    /// First node `V_e/2`, m³.
    start: f64,
    /// `1/Δv`, 1/m³.
    inv_step: f64,
    /// `(v_i, 1/v_i, p(v_i))`.
    nodes: [(f64, f64, f64); NODES],
    /// `binom(−γ, k)`, `k = 0..=DEGREE`.
    binomial: [f64; DEGREE + 1],
}

impl GasLaw {
    /// The gas pre-charged to `precharge_pressure` (Pa) at `precharge_volume` (m³), with
    /// polytropic index `gamma`, tabulated about `equilibrium_volume` (m³, > 0).
    pub(crate) fn new(
        precharge_pressure: f64,
        precharge_volume: f64,
        gamma: f64,
        equilibrium_volume: f64,
    ) -> Self {
        let mut law = GasLaw {
            precharge_pressure,
            precharge_volume,
            gamma,
            start: equilibrium_volume / 2.0,
            inv_step: NODES_PER_VOLUME / equilibrium_volume,
            nodes: [(0.0, 0.0, 0.0); NODES],
            binomial: [0.0; DEGREE + 1],
        };
        let step = equilibrium_volume / NODES_PER_VOLUME;
        for i in 0..NODES {
            let v = law.start + i as f64 * step;
            law.nodes[i] = (v, 1.0 / v, law.exact(v));
        }
        let mut c = 1.0;
        for (k, b) in law.binomial.iter_mut().enumerate() {
            *b = c;
            c *= (-gamma - k as f64) / (k as f64 + 1.0);
        }
        law
    }

    /// `P_p (V_p/V)^γ` by `powf` (the volume floored at 1e-12 m³).
    pub(crate) fn exact(&self, volume: f64) -> f64 {
        self.precharge_pressure * (self.precharge_volume / volume.max(1e-12)).powf(self.gamma)
    }

    /// Gas pressure at `volume`, Pa absolute.
    #[inline]
    pub(crate) fn pressure(&self, volume: f64) -> f64 {
        let s = (volume - self.start) * self.inv_step + 0.5;
        // `!(s >= 0)` also sends NaN to `exact` (which floors it, as the law always did).
        if !(s >= 0.0 && s < NODES as f64) {
            return self.exact(volume);
        }
        let (v, inv_v, p) = self.nodes[s as usize];
        p * self.series((volume - v) * inv_v)
    }

    /// `(1 + e)^{−γ}` to degree 11 by Estrin's scheme.
    #[inline]
    fn series(&self, e: f64) -> f64 {
        let c = &self.binomial;
        let e2 = e * e;
        let e4 = e2 * e2;
        let p = |i: usize| c[i] + e * c[i + 1];
        let q = |i: usize| p(i) + e2 * p(i + 2);
        q(0) + e4 * (q(4) + e4 * q(8))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> GasLaw {
        // The default HP accumulator: 1 MPa, 2 × 0.87 l, at 1.5 MPa.
        let (pp, vp, g) = (1e6, 1.74e-3, 1.4);
        GasLaw::new(pp, vp, g, vp * (pp / 1.5e6f64).powf(1.0 / g))
    }

    /// The table and its series are `powf`'s law to `1e-15` (measured: 6.7e-16) over the table, across its
    /// nodes' midpoints and ends, and `powf` itself outside it.
    #[test]
    fn tabulated_law_is_the_power_law() {
        for g in [1.0, 1.4, 1.67] {
            let mut l = law();
            l = GasLaw::new(l.precharge_pressure, l.precharge_volume, g, 2.0 * l.start);
            let ve = 2.0 * l.start;
            let mut worst = (0.0f64, 0.0);
            for i in 0..=40_000 {
                let v = ve * (0.45 + i as f64 * 2.15 / 40_000.0);
                let (got, want) = (l.pressure(v), l.exact(v));
                let err = (got / want - 1.0).abs();
                if err > worst.0 {
                    worst = (err, v / ve);
                }
            }
            assert!(worst.0 < 1e-15, "γ {g}: {:e} at V/V_e {}", worst.0, worst.1);
            for v in [0.48 * ve, 2.6 * ve, 10.0 * ve, 1e-13] {
                assert_eq!(l.pressure(v), l.exact(v));
            }
            assert_eq!(l.pressure(f64::NAN), l.exact(f64::NAN));
        }
    }
}
