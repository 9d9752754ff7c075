//! The one home of number formatting: every human-readable output (reports, tables, charts,
//! the commands' text) and the numbers of the data files. The readable formatters share two
//! rules:
//!
//! - a non-finite value is written [`NOT_AVAILABLE`] ("n/a"), never `NaN` or `inf`;
//! - no number is written with more than [`MAX_DIGITS`] significant digits: a fixed-decimal
//!   form that would need more (a frequency of 1e300 Hz with two decimals has 303 digits)
//!   falls back to exponent form, and shortest round-trip forms are rounded to
//!   [`MAX_DIGITS`] digits first.
//!
//! Data files (CSV, JSON, TOML) keep every digit instead, so that they read back as the
//! same `f64`: [`data_number`].
//!
//! | output | function |
//! |---|---|
//! | the report's numbers | [`number`] (= [`significant`]`(v, 4)`) |
//! | the paper's values, the report's ranges | [`paper_number`] |
//! | relative differences, calibration errors | [`percent`] |
//! | values already in percent | [`percent_value`] |
//! | frequencies | [`frequency_hz`] |
//! | rank correlations | [`correlation`] |
//! | designs and indices of `hiirs optimize` and `hiirs pareto` | [`table_value`] |
//! | the tables of `hiirs calibrate` | [`calibration_value`] |
//! | bounds of design variables | [`bound`] |
//! | chart axis ticks | [`tick`] |
//! | `format!("{:.4}", v)`, `{:.1}`, `{:.0}` … | [`fixed`]`(v, 4)` … |
//! | `format!("{:+.3}", v)` … | [`signed`]`(v, 3)` … |
//! | `format!("{:.4e}", v)` … | [`scientific`]`(v, 4)` … |
//! | numbers in CSV files | [`data_number`] |

/// The text of a value that cannot be shown: NaN or infinite.
pub const NOT_AVAILABLE: &str = "n/a";

/// The most significant digits any formatter here writes.
pub const MAX_DIGITS: usize = 12;

/// A number with four significant digits, in exponent form outside `[1e-3, 1e5)` (the
/// report's numbers; see [`significant`]).
pub fn number(v: f64) -> String {
    significant(v, 4)
}

/// A number with `digits` significant digits (1 to `MAX_DIGITS − 1`: rounding up to the next
/// power of ten, 0.99996 → 1.0000, writes one more), in exponent form outside
/// `[1e-3, 1e5)`. Trailing zeros are dropped only when the shorter text is the exact value
/// (7.300e-5 → 7.3e-5, 0.05000 → 0.05, but 1.0004 stays 1.000), so a written zero is a
/// significant one.
pub fn significant(v: f64, digits: usize) -> String {
    let digits = digits.clamp(1, MAX_DIGITS - 1);
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    let exact = |short: String, full: String| {
        if short.parse::<f64>().ok() == Some(v) {
            short
        } else {
            full
        }
    };
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.prec$e}", prec = digits - 1);
        if let Some((mantissa, exp)) = s.split_once('e') {
            let m = mantissa.trim_end_matches('0').trim_end_matches('.');
            return exact(format!("{m}e{exp}"), s.clone());
        }
        return s;
    }
    let decimals = plain_decimals(a, digits);
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        exact(
            s.trim_end_matches('0').trim_end_matches('.').to_string(),
            s.clone(),
        )
    } else {
        s
    }
}

/// A number with `digits` significant digits (1 to `MAX_DIGITS − 1`, as [`significant`]) and its trailing zeros
/// kept (1.0 → "1.000"), plain in `[plain_from, 1e5)`, in exponent form outside; 0 is "0".
/// The command tables use it: `significant_padded(v, 4, 1e-2)` for designs and indices of
/// `hiirs optimize`, `significant_padded(v, 4, 1e-3)` for `hiirs calibrate`.
pub fn significant_padded(v: f64, digits: usize, plain_from: f64) -> String {
    let digits = digits.clamp(1, MAX_DIGITS - 1);
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (plain_from..1e5).contains(&a) {
        let decimals = plain_decimals(a, digits);
        format!("{v:.decimals$}")
    } else {
        format!("{v:.prec$e}", prec = digits - 1)
    }
}

/// Decimals that give `digits` significant digits to a magnitude `a` in `[1e-3, 1e5)`.
fn plain_decimals(a: f64, digits: usize) -> usize {
    (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize
}

/// A paper's value exactly as printed: the shortest text that reads back as the same number
/// (0.7338, 2696.9, 47441), in exponent form outside `[1e-3, 1e7)` (7.3e-5).
pub fn paper_number(v: f64) -> String {
    shortest(v, 1e7)
}

/// A bound of a design variable in its shortest form (0.5, 300, 5e-6), in exponent form
/// outside `[1e-3, 1e6)`.
pub fn bound(v: f64) -> String {
    shortest(v, 1e6)
}

/// The shortest round-trip text of `v` rounded to [`MAX_DIGITS`] digits (a number typed with
/// fewer digits is unchanged), in exponent form outside `[1e-3, plain_below)`.
fn shortest(v: f64, plain_below: f64) -> String {
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    let v = format!("{v:.prec$e}", prec = MAX_DIGITS - 1)
        .parse::<f64>()
        .unwrap_or(v);
    let a = v.abs();
    if a != 0.0 && !(1e-3..plain_below).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `v` with `decimals` decimals (`format!("{v:.4}")` for `fixed(v, 4)`); in exponent form
/// with four significant digits when that would need more than [`MAX_DIGITS`] digits.
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    let decimals = decimals.min(MAX_DIGITS - 1);
    bounded(format!("{v:.decimals$}"), || format!("{v:.3e}"))
}

/// `v` with its sign always written and `decimals` decimals (`format!("{v:+.3}")` for
/// `signed(v, 3)`: correlations, loadings); like [`fixed`] otherwise.
pub fn signed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    let decimals = decimals.min(MAX_DIGITS - 1);
    bounded(format!("{v:+.decimals$}"), || format!("{v:+.3e}"))
}

/// `v` in exponent form with `decimals` decimals in the mantissa (`format!("{v:.4e}")` for
/// `scientific(v, 4)`), at most `MAX_DIGITS − 1` decimals.
pub fn scientific(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    let decimals = decimals.min(MAX_DIGITS - 1);
    format!("{v:.decimals$e}")
}

/// `text` when it has at most [`MAX_DIGITS`] significant digits, else `fallback()`.
fn bounded(text: String, fallback: impl FnOnce() -> String) -> String {
    if significant_digits(&text) <= MAX_DIGITS {
        text
    } else {
        fallback()
    }
}

/// The significant digits of a written number: its digits from the first non-zero one, up
/// to an exponent.
pub fn significant_digits(text: &str) -> usize {
    let mantissa = text.split(['e', 'E']).next().unwrap_or("");
    mantissa
        .chars()
        .filter(char::is_ascii_digit)
        .skip_while(|&c| c == '0')
        .count()
}

/// A signed percentage with one decimal, from a fraction: 0.0735 → "+7.3 %".
pub fn percent(fraction: f64) -> String {
    if !fraction.is_finite() {
        return NOT_AVAILABLE.into();
    }
    format!("{} %", signed(100.0 * fraction, 1))
}

/// A percentage with two decimals, from a value already in percent: 7.35 → "7.35 %".
pub fn percent_value(value: f64) -> String {
    if !value.is_finite() {
        return NOT_AVAILABLE.into();
    }
    format!("{} %", fixed(value, 2))
}

/// A frequency with two decimals and its unit: 3.6 → "3.60 Hz".
pub fn frequency_hz(f: f64) -> String {
    if !f.is_finite() {
        return NOT_AVAILABLE.into();
    }
    format!("{} Hz", fixed(f, 2))
}

/// A compact axis tick label: three decimals at most, trailing zeros dropped, in
/// `[1e-2, 1e5)`; exponent form with one decimal otherwise (2.5e-3).
pub fn tick(v: f64) -> String {
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e5).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// A design's value or an index in the tables of `hiirs optimize` and `hiirs pareto`: four
/// significant digits with their trailing zeros, plain in `[1e-2, 1e5)`
/// ([`significant_padded`]).
pub fn table_value(v: f64) -> String {
    significant_padded(v, 4, 1e-2)
}

/// A number in the tables of `hiirs calibrate`: four significant digits with their trailing
/// zeros, plain in `[1e-3, 1e5)` ([`significant_padded`]).
pub fn calibration_value(v: f64) -> String {
    significant_padded(v, 4, 1e-3)
}

/// A rank correlation with its sign and three decimals (+0.512), [`NOT_AVAILABLE`] when it
/// is undefined (`None`: a constant sample or too few points).
pub fn correlation(rho: Option<f64>) -> String {
    rho.map_or_else(|| NOT_AVAILABLE.into(), |r| signed(r, 3))
}

/// A number in a data file: the shortest text that reads back as the same `f64` (Rust's
/// `Display`: `0.1`, `1e-7` as `0.0000001`, `NaN`, `inf`). Unlike the readable formatters
/// it keeps every digit and writes non-finite values as Rust does, so that a file reads back
/// exactly.
pub fn data_number(v: f64) -> String {
    v.to_string()
}

/// The line of a search's text report that counts the designs the model could not
/// evaluate and the search set aside as infeasible (none: no line).
///
/// ```
/// assert_eq!(hiirs_report::format::set_aside_line(0, 100), None);
/// assert!(hiirs_report::format::set_aside_line(3, 100).unwrap().starts_with("3 of 100"));
/// ```
pub fn set_aside_line(set_aside: usize, evaluations: usize) -> Option<String> {
    (set_aside > 0).then(|| {
        format!(
            "{set_aside} of {evaluations} evaluated designs were set aside as infeasible: the \
             model could not evaluate them (the equivalent-linear model's fixed point does not \
             converge on some nearly locked struts, docs/model.md §10)\n"
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The decade of a finite non-zero `v`: the exponent Rust's `{:e}` writes (exact, where
    /// `log10` may round a value just below a power of ten onto it).
    fn decade(v: f64) -> i32 {
        let text = format!("{v:e}");
        text.split_once('e').unwrap().1.parse().unwrap()
    }

    /// Whether `log10(|v|)` is a whole number: `v` is a power of ten or so close to one that
    /// `log10` rounds onto it. The formatters' decimals there are pinned by
    /// [`written_cases_of_every_formatter`] instead of [`four_digits`].
    fn on_a_power_of_ten(v: f64) -> bool {
        v.abs().log10().fract() == 0.0
    }

    /// `v` with four significant digits as Rust writes it: `{:.3e}` outside `[plain_from,
    /// 1e5)`, else `{:.d}` with the decimals of four digits in `v`'s decade (one more
    /// digit when the rounding reaches the next decade, 9.99951 → 10.000); 0 is "0".
    fn four_digits(v: f64, plain_from: f64) -> String {
        if v == 0.0 {
            "0".into()
        } else if (plain_from..1e5).contains(&v.abs()) {
            let decimals = (3 - decade(v)).max(0) as usize;
            format!("{v:.decimals$}")
        } else {
            format!("{v:.3e}")
        }
    }

    /// `text` without the trailing zeros of its mantissa (and without a bare point).
    fn without_trailing_zeros(text: &str) -> String {
        let (mantissa, exponent) = match text.split_once('e') {
            Some((m, e)) => (m, format!("e{e}")),
            None => (text, String::new()),
        };
        if !mantissa.contains('.') {
            return text.into();
        }
        format!(
            "{}{exponent}",
            mantissa.trim_end_matches('0').trim_end_matches('.')
        )
    }

    /// `v` rounded as Rust rounds it to four significant digits (`{:.3e}`), or to a whole
    /// number (`{:.0}`) when a `plain` form has more integer digits than four.
    fn rounded(v: f64, plain: bool) -> f64 {
        if plain && v.abs() >= 1e4 {
            read(&format!("{v:.0}"))
        } else {
            read(&format!("{v:.3e}"))
        }
    }

    /// The value a text reads back as.
    fn read(text: &str) -> f64 {
        text.parse()
            .unwrap_or_else(|_| panic!("{text} is not a number"))
    }

    /// Finite values across every magnitude a report prints, with signs, powers of ten and
    /// their neighbours (where `log10` rounding decides the decimals), values that round up
    /// to the next decade, and the paper's numbers.
    fn samples() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            1.0254,
            2696.9,
            0.7938,
            7.3e-5,
            47441.0,
            1.0004,
            0.05,
            255.1,
            0.7338,
            0.9567,
            0.9541,
            3.6,
            -0.0735,
            -0.1125,
            99999.5,
            9.99951,
            0.00099999,
            1e-3,
            1e-2,
            1e5,
            1e6,
            1e7,
            5e-6,
            300.0,
            0.5,
            1.0 / 3.0,
            2.0 / 3.0,
            123456.789,
            0.1 + 0.2,
            f64::MIN_POSITIVE,
            5e-324,
            1e300,
            f64::MAX,
        ];
        for e in -8..=9 {
            for m in [1.0, 1.5, 2.345678, 9.9996, 9.99949] {
                let x = m * 10f64.powi(e);
                v.extend([x, -x, x * (1.0 + f64::EPSILON), x * (1.0 - f64::EPSILON)]);
            }
        }
        // And 20 000 pseudo-random values, log-uniform over 1e-9 … 1e9 with both signs
        // (a fixed xorshift sequence, so a failure repeats).
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let x = 10f64.powf(18.0 * u - 9.0);
            v.push(if state & 1 == 0 { x } else { -x });
        }
        v
    }

    #[test]
    fn number_reads_back_as_four_significant_digits_and_drops_only_exact_zeros() {
        for v in samples() {
            let text = number(v);
            // Exponent form exactly outside [1e-3, 1e5).
            let plain = v == 0.0 || (1e-3..1e5).contains(&v.abs());
            assert_eq!(!text.contains('e'), plain, "{v:e}: {text}");
            assert_eq!(read(&text), rounded(v, plain), "{v:e}: {text}");
            if on_a_power_of_ten(v) {
                continue;
            }
            // Trailing zeros dropped exactly when the shorter text is the value itself.
            let full = four_digits(v, 1e-3);
            let short = without_trailing_zeros(&full);
            let expected = if read(&short) == v { short } else { full };
            assert_eq!(text, expected, "{v:e}");
        }
    }

    #[test]
    fn padded_numbers_keep_four_significant_digits_and_their_zeros() {
        for v in samples() {
            for plain_from in [1e-2, 1e-3] {
                let text = significant_padded(v, 4, plain_from);
                let plain = v == 0.0 || (plain_from..1e5).contains(&v.abs());
                assert_eq!(!text.contains('e'), plain, "{v:e}: {text}");
                assert_eq!(read(&text), rounded(v, plain), "{v:e}: {text}");
                if !plain {
                    assert_eq!(text, format!("{v:.3e}"), "{v:e}");
                } else if !on_a_power_of_ten(v) {
                    assert_eq!(text, four_digits(v, plain_from), "{v:e}");
                }
            }
            assert_eq!(table_value(v), significant_padded(v, 4, 1e-2));
            assert_eq!(calibration_value(v), significant_padded(v, 4, 1e-3));
        }
        assert_eq!(significant_padded(f64::INFINITY, 4, 1e-3), "n/a");
    }

    #[test]
    fn shortest_forms_are_rusts_round_trip_text_of_typed_values() {
        // Values typed with at most MAX_DIGITS digits, as a paper's table or a user's bound.
        let typed = [
            0.0, 1.0254, 2696.9, 7.3e-5, 47441.0, 0.7338, -7.35, 3.6, 5e-6, 300.0, 0.5, 1e6, 2.5e6,
            1.2e7, 123456.789, 0.000999, 1e-3, -11.25,
        ];
        for v in typed {
            for (text, plain_below) in [(paper_number(v), 1e7), (bound(v), 1e6)] {
                assert_eq!(read(&text), v, "{v:e} reads back");
                let plain = v == 0.0 || (1e-3..plain_below).contains(&v.abs());
                let rust = if plain {
                    format!("{v}")
                } else {
                    format!("{v:e}")
                };
                assert_eq!(text, rust, "{v:e}");
            }
        }
        // Computed values are rounded to MAX_DIGITS digits instead of 17.
        assert_eq!(paper_number(0.1 + 0.2), "0.3");
        assert_eq!(paper_number(1.0 / 3.0), "0.333333333333");
    }

    #[test]
    fn tick_labels_round_to_three_decimals_or_one_in_exponent_form() {
        for v in samples() {
            let text = tick(v);
            if v == 0.0 {
                assert_eq!(text, "0");
            } else if (1e-2..1e5).contains(&v.abs()) {
                let three = format!("{v:.3}");
                assert_eq!(read(&text), read(&three), "{v:e}: {text}");
                assert!(three.starts_with(&text), "{v:e}: {text} of {three}");
                assert!(!text.contains('e'), "{v:e}: {text}");
                let decimals = text.split_once('.').map(|(_, d)| d);
                assert!(
                    decimals.is_none_or(|d| !d.is_empty() && !d.ends_with('0')),
                    "{v:e}: {text}"
                );
            } else {
                assert_eq!(text, format!("{v:.1e}"), "{v:e}");
            }
        }
    }

    #[test]
    fn written_cases_of_every_formatter() {
        // value, number, table_value, calibration_value, tick, paper_number, bound
        #[rustfmt::skip]
        let cases: [(f64, [&str; 6]); 26] = [
            (0.0, ["0", "0", "0", "0", "0", "0"]),
            (-0.0, ["0", "0", "0", "0", "-0", "-0"]),
            (1.0, ["1", "1.000", "1.000", "1", "1", "1"]),
            (1.0254, ["1.025", "1.025", "1.025", "1.025", "1.0254", "1.0254"]),
            (1.0004, ["1.000", "1.000", "1.000", "1", "1.0004", "1.0004"]),
            (2696.9, ["2697", "2697", "2697", "2696.9", "2696.9", "2696.9"]),
            (47441.0, ["47441", "47441", "47441", "47441", "47441", "47441"]),
            (7.3e-5, ["7.3e-5", "7.300e-5", "7.300e-5", "7.3e-5", "7.3e-5", "7.3e-5"]),
            (0.05, ["0.05", "0.05000", "0.05000", "0.05", "0.05", "0.05"]),
            (0.005, ["0.005", "5.000e-3", "0.005000", "5.0e-3", "0.005", "0.005"]),
            (-0.1125, ["-0.1125", "-0.1125", "-0.1125", "-0.113", "-0.1125", "-0.1125"]),
            (1.0 / 3.0, ["0.3333", "0.3333", "0.3333", "0.333", "0.333333333333", "0.333333333333"]),
            (0.1 + 0.2, ["0.3000", "0.3000", "0.3000", "0.3", "0.3", "0.3"]),
            (9.99951, ["10.000", "10.000", "10.000", "10", "9.99951", "9.99951"]),
            (0.99996, ["1.0000", "1.0000", "1.0000", "1", "0.99996", "0.99996"]),
            (99999.5, ["100000", "100000", "100000", "99999.5", "99999.5", "99999.5"]),
            (0.00099999, ["1.000e-3", "1.000e-3", "1.000e-3", "1.0e-3", "9.9999e-4", "9.9999e-4"]),
            (1e-3, ["0.001", "1.000e-3", "0.001000", "1.0e-3", "0.001", "0.001"]),
            (1e3, ["1000", "1000", "1000", "1000", "1000", "1000"]),
            (999.9999999999999, ["1000", "1000", "1000", "1000", "1000", "1000"]),
            (1000.0000000000001, ["1000", "1000", "1000", "1000", "1000", "1000"]),
            (1e5, ["1e5", "1.000e5", "1.000e5", "1.0e5", "100000", "100000"]),
            (1e6, ["1e6", "1.000e6", "1.000e6", "1.0e6", "1000000", "1e6"]),
            (123456.789, ["1.235e5", "1.235e5", "1.235e5", "1.2e5", "123456.789", "123456.789"]),
            (5e-324, ["4.941e-324", "4.941e-324", "4.941e-324", "4.9e-324", "5e-324", "5e-324"]),
            (1e300, ["1e300", "1.000e300", "1.000e300", "1.0e300", "1e300", "1e300"]),
        ];
        for (v, expected) in cases {
            let written = [
                number(v),
                table_value(v),
                calibration_value(v),
                tick(v),
                paper_number(v),
                bound(v),
            ];
            assert_eq!(written, expected.map(String::from), "{v:e}");
        }
        assert_eq!(number(f64::NAN), "n/a");
        assert_eq!(tick(2.5e-3), "2.5e-3");
        assert_eq!(tick(12.5), "12.5");
    }

    #[test]
    fn correlations_are_signed_with_three_decimals() {
        assert_eq!(correlation(Some(0.5)), "+0.500");
        assert_eq!(correlation(Some(-1.0)), "-1.000");
        assert_eq!(correlation(Some(0.0)), "+0.000");
        assert_eq!(correlation(None), "n/a");
        for k in -1000..=1000 {
            let r = f64::from(k) / 1000.0;
            assert_eq!(correlation(Some(r)), format!("{r:+.3}"));
        }
    }

    #[test]
    fn data_numbers_keep_every_digit() {
        for v in samples() {
            assert_eq!(read(&data_number(v)), v, "{v:e}");
        }
        assert_eq!(data_number(1e-7), "0.0000001");
        assert_eq!(data_number(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(data_number(f64::NAN), "NaN");
        assert_eq!(data_number(f64::INFINITY), "inf");
    }

    #[test]
    fn fixed_decimal_forms_match_format_for_everyday_numbers() {
        for v in samples().into_iter().filter(|v| v.abs() < 1e7) {
            assert_eq!(fixed(v, 4), format!("{v:.4}"), "{v:e}");
            assert_eq!(fixed(v, 0), format!("{v:.0}"), "{v:e}");
            assert_eq!(signed(v, 3), format!("{v:+.3}"), "{v:e}");
            assert_eq!(scientific(v, 4), format!("{v:.4e}"), "{v:e}");
            assert_eq!(frequency_hz(v), format!("{v:.2} Hz"), "{v:e}");
            assert_eq!(percent_value(v), format!("{v:.2} %"), "{v:e}");
            assert_eq!(
                percent(v / 1e3),
                format!("{:+.1} %", 100.0 * (v / 1e3)),
                "{v:e}"
            );
        }
        assert_eq!(percent(-0.0735), "-7.3 %");
        assert_eq!(percent(0.1), "+10.0 %");
        assert_eq!(percent_value(7.35), "7.35 %");
        assert_eq!(frequency_hz(3.6), "3.60 Hz");
        assert_eq!(signed(0.5, 2), "+0.50");
    }

    #[test]
    fn no_formatter_writes_more_than_max_digits_or_nan() {
        let mut values = samples();
        values.extend([1e300, -1e300, f64::MAX, 1e15 + 0.3, 123456789012345.0]);
        type Named = (&'static str, fn(f64) -> String);
        let formatters: [Named; 12] = [
            ("number", number),
            ("significant 40", |v| significant(v, 40)),
            ("padded", |v| significant_padded(v, 40, 1e-3)),
            ("paper_number", paper_number),
            ("bound", bound),
            ("fixed 4", |v| fixed(v, 4)),
            ("fixed 30", |v| fixed(v, 30)),
            ("signed 3", |v| signed(v, 3)),
            ("scientific 30", |v| scientific(v, 30)),
            ("percent", percent),
            ("percent_value", percent_value),
            ("frequency_hz", frequency_hz),
        ];
        for (name, f) in formatters {
            for &v in &values {
                let text = f(v);
                assert!(
                    significant_digits(&text) <= MAX_DIGITS,
                    "{name}({v:e}) = {text}"
                );
                assert!(!text.contains("NaN") && !text.contains("inf"), "{name}");
            }
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(f(v), NOT_AVAILABLE, "{name}({v})");
            }
        }
        assert_eq!(frequency_hz(1e300), "1.000e300 Hz");
        assert_eq!(tick(f64::NAN), NOT_AVAILABLE);
    }

    #[test]
    fn significant_digits_counts_from_the_first_non_zero_digit() {
        assert_eq!(significant_digits("0.0050"), 2);
        assert_eq!(significant_digits("-1.000e-3"), 4);
        assert_eq!(significant_digits("+7.3 %"), 2);
        assert_eq!(significant_digits("47441"), 5);
        assert_eq!(significant_digits("0"), 0);
    }
}
