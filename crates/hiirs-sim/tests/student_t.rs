//! `student_t975` against a published table of Student's t: the two-sided 95 % (upper
//! 2.5 %) critical values of the NIST/SEMATECH e-Handbook of Statistical Methods, §1.3.6.7.2
//! ("Critical values of the Student's t distribution", column 0.975), printed to 3 decimals.

use hiirs_sim::compare::student_t975;

/// df 1..30, then 40, 60, 120 and ∞ (the normal quantile 1.960).
const TABLE: [(usize, f64); 33] = [
    (1, 12.706),
    (2, 4.303),
    (3, 3.182),
    (4, 2.776),
    (5, 2.571),
    (6, 2.447),
    (7, 2.365),
    (8, 2.306),
    (9, 2.262),
    (10, 2.228),
    (11, 2.201),
    (12, 2.179),
    (13, 2.160),
    (14, 2.145),
    (15, 2.131),
    (16, 2.120),
    (17, 2.110),
    (18, 2.101),
    (19, 2.093),
    (20, 2.086),
    (21, 2.080),
    (22, 2.074),
    (23, 2.069),
    (24, 2.064),
    (25, 2.060),
    (26, 2.056),
    (27, 2.052),
    (28, 2.048),
    (29, 2.045),
    (30, 2.042),
    (40, 2.021),
    (60, 2.000),
    (120, 1.980),
];

/// Every tabulated value is reproduced to the table's rounding (±0.0005).
#[test]
fn matches_the_published_t_table() {
    for (df, t) in TABLE {
        let ours = student_t975(df);
        assert!(
            (ours - t).abs() <= 0.0005 + 1e-12,
            "df {df}: {ours} vs table {t}"
        );
    }
    // df → ∞: the standard normal quantile z(0.975) = 1.959964.
    let big = student_t975(1_000_000_000);
    assert!((big - 1.959964).abs() < 1e-6, "{big}");
    // No degrees of freedom, no interval.
    assert_eq!(student_t975(0), f64::INFINITY);
}

/// Between the table's rows the quantile decreases monotonically towards 1.96 (no jump where
/// the lookup hands over to the large-df formula).
#[test]
fn decreases_monotonically_towards_the_normal_quantile() {
    let mut last = f64::INFINITY;
    for df in 1..=1000 {
        let t = student_t975(df);
        assert!(t < last && t > 1.959963, "df {df}: {t} after {last}");
        last = t;
    }
}
