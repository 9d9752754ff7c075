//! Vector-valued adaptive Gauss–Kronrod (G7/K15) quadrature in `ln f`.
//!
//! The response PSDs span decades in frequency with sharp resonance peaks, and the
//! weightings have kinks (docs/model.md §3). Integrating in `x = ln f` makes the peaks of
//! similar width, panel boundaries sit on the weighting breakpoints, and panels are bisected
//! where the Kronrod–Gauss difference is largest until every component of the integral
//! meets the relative tolerance. The raw `|K15 − G7|` difference is used as the error
//! estimate: it bounds the Gauss rule's error, so the Kronrod result returned is typically
//! orders of magnitude more accurate than the tolerance.

/// Kronrod abscissae on [−1, 1] (positive half, QUADPACK `qk15`).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss weights of the 7-point rule at `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Number of integrand evaluations per panel.
pub const NODES_PER_PANEL: usize = 15;

/// Result of an adaptive integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrature<const N: usize> {
    /// The integrals.
    pub values: [f64; N],
    /// Their estimated absolute errors.
    pub errors: [f64; N],
    /// Integrand evaluations spent.
    pub evaluations: usize,
    /// Whether every component met the tolerance.
    pub converged: bool,
}

#[derive(Debug, Clone, Copy)]
struct Panel<const N: usize> {
    id: PanelId,
    lo: f64,
    hi: f64,
    value: [f64; N],
    error: [f64; N],
}

/// Which panel of a [`LogGrid`] a node lies in: an initial panel, or one reached from it by
/// bisections. The same panel of the same grid has the same nodes, bit for bit, in every
/// integration, so callers may cache whatever is integrand-independent at a refined panel's
/// nodes too ([`LogGrid::panel_frequencies`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PanelId {
    /// Index of the initial panel it lies in.
    initial: u32,
    /// The bisections from the initial panel, heap-numbered: 1 is the initial panel, the
    /// halves of `p` are `2p` (lower) and `2p + 1` (upper); 0 once deeper than 62 halvings.
    path: u64,
}

impl PanelId {
    /// Whether the panel is known (not deeper than 62 halvings of an initial panel).
    pub fn is_tracked(&self) -> bool {
        self.path != 0
    }

    /// Number of halvings from its initial panel.
    pub fn depth(&self) -> u32 {
        63 - self.path.leading_zeros()
    }

    /// An initial panel of a grid.
    pub(crate) fn initial(panel: usize) -> PanelId {
        PanelId {
            initial: panel as u32,
            path: 1,
        }
    }

    /// The lower (`upper` false) or upper half of the panel.
    pub(crate) fn half(&self, upper: bool) -> PanelId {
        let path = if self.path >> 62 != 0 {
            0
        } else {
            2 * self.path + upper as u64
        };
        PanelId {
            initial: self.initial,
            path,
        }
    }
}

/// A node of the integration: its panel and its place among the panel's
/// [`NODES_PER_PANEL`] nodes (the order of [`LogGrid::panel_frequencies`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Node {
    /// The panel.
    pub panel: PanelId,
    /// The node's index in the panel.
    pub index: usize,
}

impl Node {
    /// The node's index into [`LogGrid::initial_nodes`] when it is one of them.
    pub fn initial_index(&self) -> Option<usize> {
        (self.panel.path == 1).then_some(self.panel.initial as usize * NODES_PER_PANEL + self.index)
    }
}

/// The initial partition of `[ln f_min, ln f_max]` and its nodes: it does not depend on the
/// integrand, so callers can precompute whatever is design-independent (the road PSD) there.
#[derive(Debug, Clone)]
pub struct LogGrid {
    edges: Vec<f64>,
    /// [`LogGrid::initial_nodes`], computed once (an `exp` per node and integration costs a
    /// few per cent of an integration of the half-car's densities).
    initial: Vec<[f64; NODES_PER_PANEL]>,
}

impl LogGrid {
    /// Panels between `f_min`, the breakpoints inside the band and `f_max`, each segment
    /// split evenly so no panel is wider than `max_log_width` in `ln f`.
    pub fn new(f_min: f64, f_max: f64, breakpoints: &[f64], max_log_width: f64) -> Self {
        let mut cuts = vec![f_min.ln()];
        let mut inner: Vec<f64> = breakpoints
            .iter()
            .copied()
            .filter(|&b| b > f_min && b < f_max)
            .map(f64::ln)
            .collect();
        inner.sort_by(f64::total_cmp);
        cuts.extend(inner);
        cuts.push(f_max.ln());
        let mut edges = vec![cuts[0]];
        for w in cuts.windows(2) {
            let pieces = ((w[1] - w[0]) / max_log_width).ceil().max(1.0) as usize;
            for k in 1..=pieces {
                edges.push(w[0] + (w[1] - w[0]) * k as f64 / pieces as f64);
            }
        }
        let initial = edges
            .windows(2)
            .map(|w| panel_nodes(w[0], w[1]).map(f64::exp))
            .collect();
        LogGrid { edges, initial }
    }

    /// Number of initial panels.
    pub fn panels(&self) -> usize {
        self.edges.len() - 1
    }

    /// Frequencies (Hz) of the initial panels' nodes, panel by panel, `NODES_PER_PANEL` each.
    pub fn initial_nodes(&self) -> Vec<f64> {
        self.initial.iter().flatten().copied().collect()
    }

    /// The frequencies (Hz) of a panel's nodes, bit for bit those the integration passes with
    /// [`Node`]s of that panel; `None` for an untracked panel or one not of this grid.
    pub fn panel_frequencies(&self, id: PanelId) -> Option<[f64; NODES_PER_PANEL]> {
        let (lo, hi) = self.panel_bounds(id)?;
        Some(panel_nodes(lo, hi).map(f64::exp))
    }

    /// A panel's nodes with the weights of the Gauss rule for `∫ g df`: the rule's value
    /// over the panel is `Σ weight_k g(f_k)` (the rule's weight, the half-width in `ln f` and
    /// the Jacobian `f`, as `integrate` sums them); the weights of the Kronrod-only nodes are
    /// 0.
    pub(crate) fn panel_weights(&self, id: PanelId) -> Option<PanelWeights> {
        let (lo, hi) = self.panel_bounds(id)?;
        let half = 0.5 * (hi - lo);
        let frequencies = panel_nodes(lo, hi).map(f64::exp);
        let mut gauss = [0.0; NODES_PER_PANEL];
        for (k, &f) in frequencies.iter().enumerate() {
            gauss[k] = node_weights(k).1 * half * f;
        }
        Some(PanelWeights { frequencies, gauss })
    }

    /// The panel's ends in `ln f`, as `integrate` bisects them.
    fn panel_bounds(&self, id: PanelId) -> Option<(f64, f64)> {
        let p = id.initial as usize;
        if !id.is_tracked() || p + 1 >= self.edges.len() {
            return None;
        }
        let (mut lo, mut hi) = (self.edges[p], self.edges[p + 1]);
        // The halvings from the root, most significant first, as `integrate` made them.
        for bit in (0..id.depth()).rev() {
            let mid = 0.5 * (lo + hi);
            if (id.path >> bit) & 1 == 1 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some((lo, hi))
    }

    /// Integrates `∫ g(f) df` over the band, where `g(f, node)` returns `N` spectral
    /// densities at `f`; `node` says where `f` lies ([`Node::initial_index`] is its index into
    /// [`LogGrid::initial_nodes`] when it is one of them); a panel's nodes are evaluated one
    /// after the other, in order. `scale_of[i]` names the component whose magnitude also scales component `i`'s
    /// tolerance (for quantities that may cancel, such as a cross-spectrum); use `i` itself
    /// otherwise. Stops when every component's error is below `tolerance` times its scale, or
    /// when `max_evaluations` is reached (then `converged` is false).
    pub fn integrate<const N: usize, E>(
        &self,
        tolerance: f64,
        max_evaluations: usize,
        scale_of: &[usize; N],
        mut g: impl FnMut(f64, Node) -> Result<[f64; N], E>,
    ) -> Result<Quadrature<N>, E> {
        let mut panels: Vec<Panel<N>> = Vec::with_capacity(self.panels() * 4);
        let mut evaluations = 0;
        for (p, w) in self.edges.windows(2).enumerate() {
            let id = PanelId {
                initial: p as u32,
                path: 1,
            };
            let panel = eval_panel(id, w[0], w[1], Some(&self.initial[p]), &mut g)?;
            evaluations += NODES_PER_PANEL;
            panels.push(panel);
        }
        loop {
            let mut values = [0.0; N];
            let mut errors = [0.0; N];
            for p in &panels {
                for i in 0..N {
                    values[i] += p.value[i];
                    errors[i] += p.error[i];
                }
            }
            let mut scale = [0.0; N];
            for i in 0..N {
                scale[i] = values[i]
                    .abs()
                    .max(values[scale_of[i]].abs())
                    .max(f64::MIN_POSITIVE);
            }
            let converged = (0..N).all(|i| errors[i] <= tolerance * scale[i]);
            if converged || evaluations + 2 * NODES_PER_PANEL > max_evaluations {
                return Ok(Quadrature {
                    values,
                    errors,
                    evaluations,
                    converged,
                });
            }
            // Bisect the panel with the largest error relative to its component's scale.
            let (worst, _) = panels
                .iter()
                .enumerate()
                .map(|(k, p)| {
                    let e = (0..N).fold(0.0f64, |m, i| m.max(p.error[i] / scale[i]));
                    (k, e)
                })
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .expect("at least one panel");
            let Panel { id, lo, hi, .. } = panels.swap_remove(worst);
            let mid = 0.5 * (lo + hi);
            panels.push(eval_panel(id.half(false), lo, mid, None, &mut g)?);
            panels.push(eval_panel(id.half(true), mid, hi, None, &mut g)?);
            evaluations += 2 * NODES_PER_PANEL;
        }
    }
}

/// A panel's nodes (Hz) and the weights of its Gauss rule ([`LogGrid::panel_weights`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PanelWeights {
    pub frequencies: [f64; NODES_PER_PANEL],
    pub gauss: [f64; NODES_PER_PANEL],
}

/// The Kronrod and Gauss weights of node `k` of a panel (in the order of `panel_nodes`):
/// node `k` pairs with `XGK[k / 2]`, the Gauss nodes are the odd `XGK` indices and the
/// centre.
fn node_weights(k: usize) -> (f64, f64) {
    let j = if k == 14 { 7 } else { k / 2 };
    (WGK[j], if j % 2 == 1 { WG[j / 2] } else { 0.0 })
}

/// The 15 Kronrod nodes of `[lo, hi]` in `x = ln f`, in the order `eval_panel` uses them.
fn panel_nodes(lo: f64, hi: f64) -> [f64; NODES_PER_PANEL] {
    let centre = 0.5 * (lo + hi);
    let half = 0.5 * (hi - lo);
    let mut nodes = [0.0; NODES_PER_PANEL];
    for k in 0..7 {
        nodes[2 * k] = centre - half * XGK[k];
        nodes[2 * k + 1] = centre + half * XGK[k];
    }
    nodes[14] = centre;
    nodes
}

/// The Kronrod and Gauss sums of panel `[lo, hi]`; `frequencies`, when given, are its
/// nodes' `exp` (bit for bit those computed here otherwise).
fn eval_panel<const N: usize, E>(
    id: PanelId,
    lo: f64,
    hi: f64,
    frequencies: Option<&[f64; NODES_PER_PANEL]>,
    g: &mut impl FnMut(f64, Node) -> Result<[f64; N], E>,
) -> Result<Panel<N>, E> {
    let half = 0.5 * (hi - lo);
    let frequencies = match frequencies {
        Some(f) => *f,
        None => panel_nodes(lo, hi).map(f64::exp),
    };
    let mut kronrod = [0.0; N];
    let mut gauss = [0.0; N];
    for (k, &f) in frequencies.iter().enumerate() {
        let v = g(
            f,
            Node {
                panel: id,
                index: k,
            },
        )?;
        let (wk, wg) = node_weights(k);
        for i in 0..N {
            // dx-integral of g(e^x) e^x.
            let y = v[i] * f;
            kronrod[i] += wk * y;
            gauss[i] += wg * y;
        }
    }
    let mut value = [0.0; N];
    let mut error = [0.0; N];
    for i in 0..N {
        value[i] = kronrod[i] * half;
        error[i] = ((kronrod[i] - gauss[i]) * half).abs();
    }
    Ok(Panel {
        id,
        lo,
        hi,
        value,
        error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_and_a_sharp_lorentzian() {
        let grid = LogGrid::new(0.5, 80.0, &[1.0, 2.0, 4.0, 12.5], 1.0);
        let r = grid
            .integrate::<2, ()>(1e-10, 100_000, &[0, 1], |f, _| {
                // f², and a resonance of half-width 0.01 Hz at 17 Hz.
                let l = 0.01 / ((f - 17.0f64).powi(2) + 0.01f64.powi(2));
                Ok([f * f, l])
            })
            .unwrap();
        assert!(r.converged);
        let exact0 = (80f64.powi(3) - 0.5f64.powi(3)) / 3.0;
        assert!((r.values[0] - exact0).abs() / exact0 < 1e-12);
        let exact1 = (63.0f64 / 0.01).atan() - (-16.5f64 / 0.01).atan();
        assert!(
            (r.values[1] - exact1).abs() / exact1 < 1e-8,
            "{} vs {exact1}",
            r.values[1]
        );
    }

    /// Every initial node is evaluated once with its index, and the refinement (forced here
    /// by a sharp peak) only with `None`.
    #[test]
    fn cached_indices_point_at_the_initial_nodes() {
        let grid = LogGrid::new(0.5, 80.0, &[1.0, 12.5], 0.7);
        let nodes = grid.initial_nodes();
        let mut seen = vec![0usize; nodes.len()];
        let mut refined = 0;
        let r = grid
            .integrate::<1, ()>(1e-8, 100_000, &[0], |f, node| {
                match node.initial_index() {
                    Some(k) => {
                        assert_eq!(nodes[k], f);
                        seen[k] += 1;
                    }
                    None => refined += 1,
                }
                Ok([1.0 / ((f - 17.0f64).powi(2) + 0.01)])
            })
            .unwrap();
        assert!(r.converged);
        assert!(seen.iter().all(|&n| n == 1), "{seen:?}");
        assert!(refined > 0);
        assert_eq!(r.evaluations, nodes.len() + refined);
    }

    /// Every node passed to the integrand is its panel's [`LogGrid::panel_frequencies`] node,
    /// bit for bit, a panel's nodes come one after the other in order, and no panel is
    /// evaluated twice.
    #[test]
    fn refined_panels_have_their_frequencies() {
        let grid = LogGrid::new(0.5, 80.0, &[1.0, 12.5], 0.7);
        let mut panels = Vec::new();
        let r = grid
            .integrate::<1, ()>(1e-10, 100_000, &[0], |f, node| {
                let nodes = grid.panel_frequencies(node.panel).unwrap();
                assert_eq!(nodes[node.index], f, "{node:?}");
                if node.index == 0 {
                    panels.push(node.panel);
                } else {
                    assert_eq!(panels.last(), Some(&node.panel));
                }
                Ok([1.0 / ((f - 17.0f64).powi(2) + 1e-4)])
            })
            .unwrap();
        assert!(r.converged);
        assert_eq!(panels.len() * NODES_PER_PANEL, r.evaluations);
        assert!(panels.iter().any(|p| p.depth() >= 5), "{panels:?}");
        let mut distinct = panels.clone();
        distinct.sort_by_key(|p| (p.initial, p.path));
        distinct.dedup();
        assert_eq!(distinct.len(), panels.len());
        let outside = PanelId {
            initial: grid.panels() as u32,
            path: 1,
        };
        assert_eq!(grid.panel_frequencies(outside), None);
    }

    #[test]
    fn budget_exhaustion_is_reported() {
        let grid = LogGrid::new(0.5, 80.0, &[], 1.0);
        let r = grid
            .integrate::<1, ()>(1e-14, 200, &[0], |f, _| {
                Ok([1.0 / ((f - 17.0f64).powi(2) + 1e-8)])
            })
            .unwrap();
        assert!(!r.converged);
        assert!(r.evaluations <= 200);
    }
}
