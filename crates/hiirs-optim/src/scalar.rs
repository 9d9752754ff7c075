//! Bounded scalar minimisation by Brent's method.

use crate::OptimError;

/// The result of [`minimize_scalar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalarMinimum {
    /// Location of the minimum.
    pub x: f64,
    /// Function value there.
    pub fx: f64,
    /// Number of function evaluations.
    pub evaluations: usize,
    /// Whether the tolerance was met within the iteration limit (500).
    pub converged: bool,
}

const MAX_ITERATIONS: usize = 500;

/// Minimises `f` on `[lo, hi]` by Brent's method (Brent 1973, "Algorithms for Minimization
/// without Derivatives", ch. 5, procedure `localmin`): golden-section search safeguarding
/// successive parabolic interpolation. Finds a local minimum (the global one for a unimodal
/// `f`) to within about `tol` in `x` (plus a relative `sqrt(eps)·|x|`).
///
/// Errors if the interval is not finite with `lo < hi`, if `tol` is not positive, or if `f`
/// returns NaN.
pub fn minimize_scalar<F: FnMut(f64) -> f64>(
    mut f: F,
    lo: f64,
    hi: f64,
    tol: f64,
) -> Result<ScalarMinimum, OptimError> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(OptimError::InvalidBounds(format!(
            "scalar interval [{lo}, {hi}] must be finite with lo < hi"
        )));
    }
    if !(tol > 0.0 && tol.is_finite()) {
        return Err(OptimError::InvalidParameter {
            name: "tol",
            reason: format!("must be positive and finite, got {tol}"),
        });
    }
    let mut evaluations = 0;
    let mut eval = |x: f64| -> Result<f64, OptimError> {
        evaluations += 1;
        let v = f(x);
        if v.is_nan() {
            Err(OptimError::InvalidEvaluation {
                design: vec![x],
                reason: "scalar function returned NaN".into(),
            })
        } else {
            Ok(v)
        }
    };
    let golden = 0.5 * (3.0 - 5f64.sqrt());
    let sqrt_eps = f64::EPSILON.sqrt();
    let (mut a, mut b) = (lo, hi);
    let mut x = a + golden * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = eval(x)?;
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let mut converged = false;
    for _ in 0..MAX_ITERATIONS {
        let m = 0.5 * (a + b);
        let tol1 = sqrt_eps * x.abs() + tol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            converged = true;
            break;
        }
        let mut use_golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_old = e;
            e = d;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if (u - a) < tol2 || (b - u) < tol2 {
                    d = if m >= x { tol1 } else { -tol1 };
                }
                use_golden = false;
            }
        }
        if use_golden {
            e = if x >= m { a - x } else { b - x };
            d = golden * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else if d >= 0.0 {
            x + tol1
        } else {
            x - tol1
        };
        let fu = eval(u)?;
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    Ok(ScalarMinimum {
        x,
        fx,
        evaluations,
        converged,
    })
}
