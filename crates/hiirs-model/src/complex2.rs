//! Tiny fixed-size complex linear algebra: 2×2 transfer matrices of the hydraulic chain and
//! the small solves of the half-car (2×2 by Cramer's rule in the hot loop; the general 4×4 by
//! nalgebra's LU).

use nalgebra::DMatrix;

use crate::C64;

/// A 2×2 complex matrix `[[a, b], [c, d]]`, acting on the state `[P; Q]` of a hydraulic node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat2 {
    /// Row 1, column 1.
    pub a: C64,
    /// Row 1, column 2.
    pub b: C64,
    /// Row 2, column 1.
    pub c: C64,
    /// Row 2, column 2.
    pub d: C64,
}

impl Mat2 {
    /// The identity.
    pub const IDENTITY: Mat2 = Mat2 {
        a: C64::new(1.0, 0.0),
        b: C64::new(0.0, 0.0),
        c: C64::new(0.0, 0.0),
        d: C64::new(1.0, 0.0),
    };

    /// Builds a matrix from its four entries, row by row.
    pub fn new(a: C64, b: C64, c: C64, d: C64) -> Self {
        Mat2 { a, b, c, d }
    }

    /// Matrix product `self · rhs`.
    #[inline]
    pub fn mul(&self, rhs: &Mat2) -> Mat2 {
        Mat2 {
            a: self.a * rhs.a + self.b * rhs.c,
            b: self.a * rhs.b + self.b * rhs.d,
            c: self.c * rhs.a + self.d * rhs.c,
            d: self.c * rhs.b + self.d * rhs.d,
        }
    }

    /// Determinant.
    pub fn det(&self) -> C64 {
        self.a * self.d - self.b * self.c
    }
}

/// Solves the complex 2×2 system `[[a, b], [c, d]] x = r` by Cramer's rule. `None` when the
/// determinant vanishes relative to the entries.
#[inline]
pub fn solve2(m: &[[C64; 2]; 2], r: [C64; 2]) -> Option<[C64; 2]> {
    let inv = inverse_determinant(m)?;
    Some([
        (r[0] * m[1][1] - m[0][1] * r[1]) * inv,
        (m[0][0] * r[1] - m[1][0] * r[0]) * inv,
    ])
}

/// [`solve2`] for a right side `[r0, 0]` (the terms of the zero dropped): the same solution,
/// bit for bit up to the sign of a zero.
#[inline]
pub fn solve2_first(m: &[[C64; 2]; 2], r0: C64) -> Option<[C64; 2]> {
    let inv = inverse_determinant(m)?;
    Some([(r0 * m[1][1]) * inv, -(m[1][0] * r0) * inv])
}

/// `1 / det m` for Cramer's rule; `None` when the determinant vanishes relative to the
/// entries.
#[inline]
fn inverse_determinant(m: &[[C64; 2]; 2]) -> Option<C64> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    // L1 magnitudes: as good as the modulus for a singularity test, and no `hypot`.
    let l1 = |z: C64| z.re.abs() + z.im.abs();
    let scale = l1(m[0][0]) * l1(m[1][1]) + l1(m[0][1]) * l1(m[1][0]);
    let regular = l1(det) > 1e-300 + 1e-14 * scale;
    if !regular {
        return None;
    }
    Some(1.0 / det)
}

/// Solves the complex `N×N` system `A X = B` with `K` right-hand sides (nalgebra's LU with
/// partial pivoting). `None` for a (numerically) singular `A`: a pivot below 1e-14 of the
/// largest entry.
pub fn solve_dense<const N: usize, const K: usize>(
    a: [[C64; N]; N],
    b: [[C64; K]; N],
) -> Option<[[C64; K]; N]> {
    let scale = a
        .iter()
        .flat_map(|row| row.iter())
        .fold(0.0f64, |m, z| m.max(z.norm_sqr()))
        .sqrt();
    let lu = DMatrix::from_fn(N, N, |i, j| a[i][j]).lu();
    if !lu.u().diagonal().iter().all(|d| d.norm() > 1e-14 * scale) {
        return None;
    }
    let x = lu.solve(&DMatrix::from_fn(N, K, |i, k| b[i][k]))?;
    Some(std::array::from_fn(|i| std::array::from_fn(|k| x[(i, k)])))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    #[test]
    fn dense_solve_recovers_a_known_solution() {
        let a = [
            [c(4.0, 1.0), c(1.0, 0.0), c(0.0, 2.0)],
            [c(1.0, -1.0), c(3.0, 0.5), c(1.0, 0.0)],
            [c(0.0, 0.0), c(2.0, 1.0), c(5.0, -1.0)],
        ];
        let x_true = [[c(1.0, 2.0)], [c(-0.5, 0.0)], [c(0.25, -1.0)]];
        let mut b = [[c(0.0, 0.0)]; 3];
        for i in 0..3 {
            for j in 0..3 {
                b[i][0] += a[i][j] * x_true[j][0];
            }
        }
        let x = solve_dense(a, b).unwrap();
        for i in 0..3 {
            assert!((x[i][0] - x_true[i][0]).norm() < 1e-12);
        }
    }

    #[test]
    fn singular_systems_are_refused() {
        let a = [[c(1.0, 0.0), c(2.0, 0.0)], [c(2.0, 0.0), c(4.0, 0.0)]];
        assert!(solve2(&a, [c(1.0, 0.0), c(0.0, 0.0)]).is_none());
        assert!(solve_dense(a, [[c(1.0, 0.0)], [c(0.0, 0.0)]]).is_none());
    }

    /// The right side `[r0, 0]` gives [`solve2`]'s solution, bit for bit, on systems with
    /// entries over many magnitudes, and the same refusals.
    #[test]
    fn first_column_solve_equals_the_general_one() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let mantissa = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            mantissa * 10f64.powi((seed % 13) as i32 - 6)
        };
        for _ in 0..2000 {
            let mut entry = || c(next(), next());
            let m = [[entry(), entry()], [entry(), entry()]];
            let r0 = entry();
            assert_eq!(solve2_first(&m, r0), solve2(&m, [r0, c(0.0, 0.0)]), "{m:?}");
        }
        let singular = [[c(1.0, 0.0), c(2.0, 0.0)], [c(2.0, 0.0), c(4.0, 0.0)]];
        assert!(solve2_first(&singular, c(1.0, 0.0)).is_none());
    }

    #[test]
    fn cramer_matches_elimination() {
        let a = [[c(2.0, 1.0), c(-1.0, 0.3)], [c(0.5, 0.0), c(3.0, -2.0)]];
        let r = [c(1.0, 1.0), c(-2.0, 0.5)];
        let x1 = solve2(&a, r).unwrap();
        let x2 = solve_dense(a, [[r[0]], [r[1]]]).unwrap();
        assert!((x1[0] - x2[0][0]).norm() < 1e-14 && (x1[1] - x2[1][0]).norm() < 1e-14);
    }
}

/// Principal square root by the algebraic formula (no polar form: one `hypot` and one real
/// `sqrt`), several times faster than the trigonometric route of `Complex::sqrt`.
#[inline]
pub fn sqrt(z: C64) -> C64 {
    if z.re == 0.0 && z.im == 0.0 {
        return z;
    }
    let t = ((z.re.abs() + z.re.hypot(z.im)) * 0.5).sqrt();
    if z.re >= 0.0 {
        C64::new(t, z.im / (2.0 * t))
    } else {
        C64::new(z.im.abs() / (2.0 * t), t.copysign(z.im))
    }
}

#[cfg(test)]
mod sqrt_tests {
    use super::*;

    #[test]
    fn algebraic_sqrt_matches_the_polar_one() {
        for (re, im) in [
            (1.0, 0.0),
            (1.0, -3.0),
            (-2.0, 0.5),
            (-2.0, -0.5),
            (1e-9, 1e3),
            (-4.0, 0.0),
            (0.0, -1.0),
        ] {
            let z = C64::new(re, im);
            let (a, b) = (sqrt(z), z.sqrt());
            assert!((a - b).norm() <= 1e-14 * b.norm(), "{z}: {a} vs {b}");
        }
    }
}
