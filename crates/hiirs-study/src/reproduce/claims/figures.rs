//! The claims behind the report's figure captions: what each figure of the paper shows,
//! what ours shows (the peaks, directions, orders and overlaps the caption quotes) and
//! whether they agree. Ids are the figures' (`fig-5a`; Fig. 4 has three claims per panel).

use hiirs_model::SuspensionKind;
use hiirs_spectra::ResponseSpectra;

use super::peaks::{first_peak, peaks};
use super::{claim, front_indices, joined_with, text, top3, Claim, Part};
use crate::front::Extreme;
use crate::reproduce::{EvaluatedDesign, Results, ARB_KEYS, TS_KEY};
use crate::stats::Correlation;
use crate::{paper, Index, StudyError};

type Named = (String, ResponseSpectra);

/// The band in which the figures look for peaks, Hz (Fig. 6a: 0.5–20 Hz).
const BAND: (f64, f64) = (0.5, 25.0);
/// Where the interconnection's extra peak is looked for (Figs. 7, 8), Hz.
const EXTRA_PEAK: std::ops::RangeInclusive<f64> = 3.0..=4.2;
/// Where Fig. 11c's extra tire-load peaks are looked for, Hz (the paper: 3.2–3.6 Hz).
const EXTRA_PEAK_11C: std::ops::RangeInclusive<f64> = 3.0..=4.0;

/// Every figure's claims, in the report's order.
pub fn figure_claims(r: &Results) -> Result<Vec<Claim>, StudyError> {
    let mut claims = sensitivity_figures(r);
    claims.extend([fig_5a(r), fig_5b(r), fig_6a(r), fig_6b(r)?]);
    claims.extend([fig_7(r)?, fig_8(r)?, fig_9(r)]);
    claims.extend(fig_10(r));
    claims.extend([fig_11a(r), fig_11b(r), fig_11c(r), fig_11d(r)]);
    Ok(claims)
}

fn spectrum<'a>(spectra: &'a [Named], name: &str) -> Result<&'a ResponseSpectra, StudyError> {
    spectra
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, s)| s)
        .ok_or_else(|| StudyError::Numerical(format!("the spectrum of the {name} is missing")))
}

/// Fig. 4a–c: per objective, whether our top three are the paper's set, in its order, and
/// whether they share more than 90 %.
fn sensitivity_figures(r: &Results) -> Vec<Claim> {
    let mut claims = Vec::new();
    for (o, objective) in r.sensitivity.objectives.iter().enumerate() {
        let (top, cumulative) = top3(r, *objective);
        let paper_top: &[&str] = if objective.paper_row().unwrap_or(o) == 2 {
            &paper::TOP3_J3
        } else {
            &paper::TOP3_J1_J2
        };
        let same_set = paper_top.iter().all(|p| top.iter().any(|t| t == p));
        let same_order = top.iter().zip(paper_top).all(|(a, b)| a == b);
        let id = format!("fig-4{}", ['a', 'b', 'c'][o.min(2)]);
        let s = objective.symbol();
        let ours = vec![text(top.join(", "))];
        claims.push(claim(
            &format!("{id}-top-three"),
            &format!(
                "For {s} the top three are {} with more than {:.0} % cumulative.",
                paper_top.join(", "),
                100.0 * paper::TOP3_CUMULATIVE
            ),
            ours.clone(),
            same_set,
        ));
        claims.push(claim(
            &format!("{id}-order"),
            &format!(
                "For {s} the order of the top three is {}.",
                paper_top.join(", ")
            ),
            ours,
            same_order,
        ));
        let mut share = claim(
            &format!("{id}-cumulative"),
            &format!(
                "For {s} the top three share more than {:.0} %.",
                100.0 * paper::TOP3_CUMULATIVE
            ),
            vec![Part::Percent(cumulative)],
            cumulative > paper::TOP3_CUMULATIVE,
        );
        share.paper = Some(paper::TOP3_CUMULATIVE);
        claims.push(share);
    }
    claims
}

fn initial_of(r: &Results, kind: SuspensionKind) -> &EvaluatedDesign {
    r.initial
        .iter()
        .find(|d| d.kind == kind)
        .unwrap_or(&r.initial[0])
}

/// Fig. 5a: J1 falls for all three suspensions and the optimised HIIRS is lowest.
fn fig_5a(r: &Results) -> Claim {
    let o = &r.ride;
    let trio = [(&o.ts, "TS"), (&o.arb, "ARB"), (&o.hiirs, "HIIRS")];
    let j1 = |d: &EvaluatedDesign| d.indices.ride_comfort;
    let mut ours = vec![text("J1 falls from ")];
    for (k, (d, name)) in trio.iter().enumerate() {
        if k > 0 {
            ours.push(text(", "));
        }
        ours.extend([Part::Number(j1(initial_of(r, d.kind))), text(" to ")]);
        ours.extend([Part::Number(j1(d)), text(format!(" ({name})"))]);
    }
    let all_fall = trio.iter().all(|(d, _)| j1(d) < j1(initial_of(r, d.kind)));
    let best = trio
        .iter()
        .min_by(|a, b| j1(a.0).total_cmp(&j1(b.0)))
        .map(|(d, _)| d.kind)
        .unwrap_or(SuspensionKind::Ts);
    let falls = if all_fall { "falls" } else { "does not fall" };
    ours.push(text(format!(
        "; it {falls} for all three; the lowest optimised J1 is the {}",
        best.label()
    )));
    claim(
        "fig-5a",
        &format!(
            "The paper's Fig. 5a compares the performances before and after optimisation: J1 falls for all three suspensions and the optimised HIIRS is lowest ({} against {} for TS and {} for ARB).",
            paper::T5_HIIRS.j1[1], paper::T5_TS.j1[1], paper::T5_ARB.j1[1]
        ),
        ours,
        all_fall && best == SuspensionKind::Hiirs,
    )
}

/// The names of Fig. 5b's bars and the optimised/initial ratios, ours and the paper's.
pub fn parameter_ratios(r: &Results) -> ([&'static str; 6], [f64; 6], [f64; 6]) {
    let o = &r.ride;
    let init = initial_of(r, SuspensionKind::Hiirs);
    let [k0, k1, k2] = paper::HIIRS_KEYS;
    let ours = [
        o.hiirs.value(k0) / init.value(k0),
        o.hiirs.value(k1) / init.value(k1),
        o.hiirs.value(k2) / init.value(k2),
        o.ts.value(TS_KEY) / init.value(TS_KEY),
        o.arb.value(ARB_KEYS[0]) / init.value(ARB_KEYS[0]),
        o.arb.value(ARB_KEYS[1]) / init.value(ARB_KEYS[1]),
    ];
    let p = paper::INITIAL_HIIRS_PARAMS;
    let theirs = [
        paper::T5_HIIRS_PARAMS[0] / p[0],
        paper::T5_HIIRS_PARAMS[1] / p[1],
        paper::T5_HIIRS_PARAMS[2] / p[2],
        paper::T5_TS_DAMPING / paper::INITIAL_DAMPING,
        paper::T5_ARB_PARAMS[0] / paper::INITIAL_ARB_STIFFNESS,
        paper::T5_ARB_PARAMS[1] / paper::INITIAL_DAMPING,
    ];
    (
        ["R", "D_c", "q_m", "c_e TS", "k_a ARB", "c_e ARB"],
        ours,
        theirs,
    )
}

/// The direction of a parameter's change from its initial value.
fn direction(ratio: f64) -> std::cmp::Ordering {
    ratio.partial_cmp(&1.0).unwrap_or(std::cmp::Ordering::Equal)
}

/// Fig. 5b: the direction in which each optimised parameter moved.
fn fig_5b(r: &Results) -> Claim {
    let (names, ours, theirs) = parameter_ratios(r);
    let same: Vec<&str> = names
        .iter()
        .zip(ours.iter().zip(&theirs))
        .filter(|(_, (a, b))| direction(**a) == direction(**b))
        .map(|(n, _)| *n)
        .collect();
    let mut parts = joined_with(
        &names.iter().zip(&ours).collect::<Vec<_>>(),
        ", ",
        |(n, v)| vec![text(format!("{n} ×")), Part::Number(**v)],
    );
    let list = if same.is_empty() {
        "none".to_string()
    } else {
        same.join(", ")
    };
    parts.push(text(format!(
        ". The direction of change agrees for {} of {} parameters ({list})",
        same.len(),
        names.len()
    )));
    claim(
        "fig-5b",
        "The paper's Fig. 5b compares the parameters: the TS and ARB damping falls, and for the HIIRS R and q_m rise while D_c falls (a softer HIIRS).",
        parts,
        same.len() == names.len(),
    )
}

/// Fig. 6a: the optimised HIIRS has the lowest bounce acceleration.
fn fig_6a(r: &Results) -> Claim {
    let o = &r.ride;
    let mut ours = vec![text("first bounce peaks ")];
    ours.extend(joined_with(
        &r.spectra.ride,
        "; ",
        |(n, x)| match first_peak(&x.frequency, &x.bounce_acceleration, 0.5, 20.0) {
            Some((f, v)) => vec![
                text(format!("{n} ")),
                Part::Number(v),
                text(" at "),
                Part::Frequency(f),
            ],
            None => vec![text(format!("{n} none"))],
        },
    ));
    let rms = [
        ("optimised TS", o.ts.indices.bounce_acceleration),
        ("optimised ARB", o.arb.indices.bounce_acceleration),
        ("optimised HIIRS", o.hiirs.indices.bounce_acceleration),
    ];
    ours.push(text("; weighted bounce RMS "));
    ours.extend(joined_with(&rms, ", ", |(n, v)| {
        vec![text(format!("{n} ")), Part::Number(*v)]
    }));
    let lowest = rms
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(n, _)| *n)
        .unwrap_or_default();
    ours.push(text(format!("; the lowest is the {lowest}")));
    let [h, t, a] = [paper::T5_HIIRS, paper::T5_TS, paper::T5_ARB].map(|p| p.bounce[1]);
    claim(
        "fig-6a",
        &format!("The paper's Fig. 6a overlays the bounce acceleration PSDs of the three ride-comfort optima; its Table 5 gives the optimised HIIRS the lowest bounce RMS ({h} against {t} for TS and {a} for ARB)."),
        ours,
        lowest == "optimised HIIRS",
    )
}

/// Fig. 6b: the optimised ARB's roll acceleration PSD is the lowest at every frequency.
fn fig_6b(r: &Results) -> Result<Claim, StudyError> {
    let s = &r.spectra.ride;
    let arb = spectrum(s, "optimised ARB")?;
    let (Some(&f0), Some(&f1)) = (arb.frequency.first(), arb.frequency.last()) else {
        return Err(StudyError::Numerical(
            "the spectrum of the optimised ARB is empty".into(),
        ));
    };
    let lowest_at = |k: usize| {
        s.iter()
            .all(|(_, x)| arb.roll_acceleration[k] <= x.roll_acceleration[k] * (1.0 + 1e-12))
    };
    let share = (0..arb.frequency.len()).filter(|&k| lowest_at(k)).count() as f64
        / arb.frequency.len() as f64;
    Ok(claim(
        "fig-6b",
        "The paper's Fig. 6b shows the roll acceleration PSD of the optimised ARB minimal at every frequency.",
        vec![
            text("the optimised ARB's roll PSD is the lowest of the three at "),
            Part::Fixed { value: 100.0 * share, decimals: 0 },
            text(" % of the frequencies from "),
            Part::Frequency(f0),
            text(" to "),
            Part::Frequency(f1),
        ],
        share > 0.95,
    ))
}

/// `name at f1, f2 Hz` for each curve, `; `-separated (`none` without peaks).
fn peak_lists(list: &[(String, Vec<(f64, f64)>)]) -> Vec<Part> {
    let mut out = vec![text("peaks ")];
    out.extend(joined_with(list, "; ", |(n, p)| {
        let mut parts = vec![text(format!("{n} at "))];
        if p.is_empty() {
            parts.push(text("none"));
            return parts;
        }
        parts.extend(joined_with(p, ", ", |(f, _)| {
            vec![Part::Fixed {
                value: *f,
                decimals: 2,
            }]
        }));
        parts.push(text(" Hz"));
        parts
    }));
    out.push(text(". "));
    out
}

fn all_peaks(
    spectra: &[Named],
    curve: fn(&ResponseSpectra) -> &Vec<f64>,
) -> Vec<(String, Vec<(f64, f64)>)> {
    spectra
        .iter()
        .map(|(n, x)| (n.clone(), peaks(&x.frequency, curve(x), BAND.0, BAND.1)))
        .collect()
}

/// The first peak in [`EXTRA_PEAK`].
fn near(p: &[(f64, f64)]) -> Option<f64> {
    p.iter()
        .find(|(f, _)| EXTRA_PEAK.contains(f))
        .map(|(f, _)| *f)
}

fn peaks_of<'a>(
    list: &'a [(String, Vec<(f64, f64)>)],
    name: &str,
) -> Result<&'a [(f64, f64)], StudyError> {
    list.iter()
        .find(|(n, _)| n == name)
        .map(|(_, p)| p.as_slice())
        .ok_or_else(|| StudyError::Numerical(format!("the spectrum of the {name} is missing")))
}

/// Fig. 7: the HIIRS tire load has one peak more than TS and ARB, near 3.6 Hz.
fn fig_7(r: &Results) -> Result<Claim, StudyError> {
    let tire = all_peaks(&r.spectra.road, |x| &x.tire_load_left);
    let hiirs = peaks_of(&tire, "optimised HIIRS")?;
    let others_max = tire
        .iter()
        .filter(|(n, _)| n != "optimised HIIRS")
        .map(|(_, p)| p.len())
        .max()
        .unwrap_or(0);
    let extra = near(hiirs);
    let mut ours = peak_lists(&tire);
    ours.push(text(format!(
        "The HIIRS has {} peaks against at most {others_max} for TS and ARB",
        hiirs.len()
    )));
    match extra {
        Some(f) => ours.extend([
            text(", with a peak at "),
            Part::Frequency(f),
            text(format!(" (paper {} Hz)", paper::EXTRA_TIRE_PEAK_HZ)),
        ]),
        None => ours.push(text(", with no peak between 3.0 and 4.2 Hz")),
    }
    Ok(claim(
        "fig-7",
        &format!(
            "The paper's Fig. 7 shows the tire dynamic load PSDs of the road-holding optima: the HIIRS curve has {} peaks, one more than TS and ARB, the additional one at {} Hz.",
            paper::HIIRS_TIRE_PEAKS, paper::EXTRA_TIRE_PEAK_HZ
        ),
        ours,
        hiirs.len() > others_max && extra.is_some(),
    ))
}

/// Fig. 8: the HIIRS's cross-wheel response has a peak near 3.6 Hz that TS and ARB lack.
fn fig_8(r: &Results) -> Result<Claim, StudyError> {
    let cross = all_peaks(&r.spectra.road, |x| &x.magnitude[0][1]);
    let hiirs = near(peaks_of(&cross, "optimised HIIRS")?);
    let others = cross
        .iter()
        .filter(|(n, _)| n != "optimised HIIRS")
        .any(|(_, p)| near(p).is_some());
    let mut ours = peak_lists(&cross);
    match hiirs {
        Some(f) => {
            let lack = if others {
                ", but so does TS or ARB"
            } else {
                " that TS and ARB lack"
            };
            ours.extend([
                text("The HIIRS has a peak at "),
                Part::Frequency(f),
                text(lack),
            ]);
        }
        None => ours.push(text("The HIIRS has no peak between 3.0 and 4.2 Hz")),
    }
    Ok(claim(
        "fig-8",
        &format!(
            "The paper's Fig. 8 shows the amplitude of the left wheel displacement per right road input: the HIIRS curve has an additional peak near {} Hz (the interconnection).",
            paper::EXTRA_TIRE_PEAK_HZ
        ),
        ours,
        hiirs.is_some() && !others,
    ))
}

/// Smallest and largest of `values`.
fn span(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    (
        values.clone().fold(f64::INFINITY, f64::min),
        values.fold(f64::NEG_INFINITY, f64::max),
    )
}

/// Fig. 9: the ranges of our front overlap the paper's X1–X3 in J1, J2 and J3.
fn fig_9(r: &Results) -> Claim {
    let f = &r.front;
    let units = ["m/s²", "N", "W"];
    let ours_spans: Vec<(f64, f64)> = Index::PAPER
        .iter()
        .map(|j| span(f.front.iter().map(|d| j.value(&d.indices))))
        .collect();
    let pick: [fn(&paper::ParetoPoint) -> f64; 3] = [|p| p.j1, |p| p.j2, |p| p.j3];
    let paper_spans: Vec<(f64, f64)> = pick
        .iter()
        .map(|g| span(paper::TABLE8.iter().map(g)))
        .collect();
    let overlaps: Vec<bool> = ours_spans
        .iter()
        .zip(&paper_spans)
        .map(|(o, p)| o.0 <= p.1 && p.0 <= o.1)
        .collect();
    let mut ours = vec![text(format!(
        "{} front designs from {} evaluations; ",
        f.front.len(),
        f.evaluations
    ))];
    ours.extend(joined_with(&[0, 1, 2], ", ", |&k| {
        let (lo, hi) = ours_spans[k];
        vec![
            text(format!("J{} ", k + 1)),
            Part::Number(lo),
            text("–"),
            Part::Number(hi),
            text(format!(" {}", units[k])),
        ]
    }));
    for x in Extreme::ALL {
        let i = f.extreme(x).indices;
        ours.push(text(if x == Extreme::BestRideComfort {
            "; "
        } else {
            ", "
        }));
        ours.push(text(format!("{} = (", x.name())));
        ours.extend(joined_with(&Index::PAPER, ", ", |j| {
            vec![Part::Number(j.value(&i))]
        }));
        ours.push(text(")"));
    }
    let yes_no = |o: bool| if o { "yes" } else { "no" };
    ours.push(text(format!(
        ". Our front's ranges overlap the paper's in J1: {}, J2: {}, J3: {}",
        yes_no(overlaps[0]),
        yes_no(overlaps[1]),
        yes_no(overlaps[2])
    )));
    let [(a, b), (c, d), (e, g)] = [paper_spans[0], paper_spans[1], paper_spans[2]];
    claim(
        "fig-9",
        &format!("The paper's Fig. 9 shows the NSGA-II front in (J1, J2, J3) with X1, X2, X3 marked (X1–X3 span J1 {a}–{b}, J2 {c}–{d} N, J3 {e}–{g} W)."),
        ours,
        overlaps.iter().all(|&o| o),
    )
}

/// Fig. 10a–c: the paper's conflicts between J1, J2, J3 on the front.
fn fig_10(r: &Results) -> Vec<Claim> {
    let mut claims = Vec::new();
    for (letter, c) in ['a', 'b', 'c']
        .into_iter()
        .zip(Correlation::paper_pairs(&front_indices(r)))
    {
        let (a, b) = (c.a.symbol(), c.b.symbol());
        let paper_conflict = paper::conflict(c.a, c.b).unwrap_or(false);
        let shown = if paper_conflict {
            "in conflict"
        } else {
            "not (completely) in conflict"
        };
        let found = match c.conflict {
            Some(true) => "they conflict",
            Some(false) => "they do not conflict",
            None => "undetermined",
        };
        claims.push(claim(
            &format!("fig-10{letter}"),
            &format!("The paper's Fig. 10{letter} shows {a}–{b} {shown} on the front."),
            vec![
                text(format!("Spearman ρ({a}, {b}) = ")),
                Part::Signed(c.spearman),
                text(format!(", so {found}")),
            ],
            c.conflict == Some(paper_conflict),
        ));
    }
    claims
}

/// The first peak of `curve` of every design of Fig. 11, as (name, peak).
fn first_peaks(
    r: &Results,
    curve: fn(&ResponseSpectra) -> &Vec<f64>,
) -> Vec<(String, Option<(f64, f64)>)> {
    r.spectra
        .front
        .iter()
        .map(|(n, x)| {
            (
                n.clone(),
                first_peak(&x.frequency, curve(x), BAND.0, BAND.1),
            )
        })
        .collect()
}

/// Fig. 11a: the first bounce peak is largest for the TS, then X1.
fn fig_11a(r: &Results) -> Claim {
    let mut order: Vec<(String, f64)> = first_peaks(r, |x| &x.bounce_acceleration)
        .into_iter()
        .map(|(n, p)| (n, p.map(|p| p.1).unwrap_or(f64::NAN)))
        .collect();
    order.sort_by(|a, b| b.1.total_cmp(&a.1));
    let at = |k: usize, name: &str| order.get(k).map(|o| o.0 == name).unwrap_or(false);
    let agrees = at(0, "optimised TS") && at(1, "X1");
    claim(
        "fig-11a",
        "The paper's Fig. 11a: the first bounce peak is largest for the optimised TS, then X1, and lowest for X2 and X3.",
        joined_with(&order, " > ", |(n, v)| vec![text(format!("{n} ")), Part::Number(*v)]),
        agrees,
    )
}

/// Fig. 11b: the HIIRS's first roll peak lies above the TS's.
fn fig_11b(r: &Results) -> Claim {
    let roll = first_peaks(r, |x| &x.roll_acceleration);
    let ts = roll
        .iter()
        .find(|(n, _)| n == "optimised TS")
        .and_then(|(_, p)| *p);
    let xs: Vec<f64> = roll
        .iter()
        .filter(|(n, _)| n != "optimised TS")
        .filter_map(|(_, p)| p.map(|p| p.0))
        .collect();
    let higher = ts.is_some_and(|t| !xs.is_empty() && xs.iter().all(|&f| f > t.0));
    let mut ours = vec![text("first roll peaks ")];
    ours.extend(joined_with(&roll, "; ", |(n, p)| match p {
        Some((f, _)) => vec![text(format!("{n} at ")), Part::Frequency(*f)],
        None => vec![text(format!("{n} at none"))],
    }));
    let lies = if higher { "lies" } else { "does not lie" };
    ours.push(text(format!(
        ". The HIIRS's first roll peak {lies} above the TS's"
    )));
    claim(
        "fig-11b",
        &format!(
            "The paper's Fig. 11b: the first roll peak of the optimised HIIRS is near {} Hz, that of the TS near {} Hz (the accumulator adds roll stiffness).",
            paper::ROLL_PEAK_HZ[0], paper::ROLL_PEAK_HZ[1]
        ),
        ours,
        higher,
    )
}

/// Fig. 11c: every X has more tire-load peaks than the TS, one of them at 3–4 Hz.
fn fig_11c(r: &Results) -> Claim {
    let tire = all_peaks(&r.spectra.front, |x| &x.tire_load_left);
    let ts_count = tire
        .iter()
        .find(|(n, _)| n == "optimised TS")
        .map(|(_, p)| p.len())
        .unwrap_or(0);
    let extra_all = tire
        .iter()
        .filter(|(n, _)| n != "optimised TS")
        .all(|(_, p)| p.len() > ts_count && p.iter().any(|(f, _)| EXTRA_PEAK_11C.contains(f)));
    let mut ours = peak_lists(&tire);
    ours.push(text(if extra_all {
        "Every X has more peaks than the TS, one between 3.0 and 4.0 Hz"
    } else {
        "Not every X has an additional peak between 3.0 and 4.0 Hz"
    }));
    claim(
        "fig-11c",
        "The paper's Fig. 11c: compared with the TS, the optimised HIIRS tire load PSDs have additional peaks at 3.2–3.6 Hz.",
        ours,
        extra_all,
    )
}

/// Fig. 11d: the harvested power rises from X1 to X2 to X3.
fn fig_11d(r: &Results) -> Claim {
    let p: Vec<f64> = Extreme::ALL
        .map(|x| r.front.extreme(x).indices.harvested_power)
        .to_vec();
    let [x1, x2, x3] = paper::TABLE8.map(|p| p.j3);
    claim(
        "fig-11d",
        &format!("The paper's Fig. 11d: the harvested power rises from X1 ({x1} W) to X2 ({x2} W) to X3 ({x3} W)."),
        joined_with(&p, ", ", |v| vec![Part::Number(*v), text(" W")]),
        p[0] < p[1] && p[1] < p[2],
    )
}
