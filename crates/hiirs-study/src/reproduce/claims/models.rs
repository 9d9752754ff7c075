//! Verdicts on the HIIRS found with each model ([`super::super::models`]), judged by the
//! nonlinear model: whether each optimum's prediction lies within the 95 % interval of its
//! nonlinear mean, whether the equivalent model's J1 and J2 optima beat the linear model's
//! (paired over the same seeded roads, by more than the difference's interval), whether the HIIRS still beats the optimised TS and
//! ARB, and which front covers more hypervolume nonlinearly. These are this project's
//! questions, not the paper's: `claims.json` keeps them apart (`models`).

use hiirs_model::{HiirsModel, SuspensionKind};
use hiirs_sim::compare::student_t975;

use super::{claim, text, Claim, Part};
use crate::front_verify::NonlinearFigures;
use crate::reproduce::models::{figure, ModelComparison, ModelOptimum, OBJECTIVES};
use crate::reproduce::Results;
use crate::Index;

/// The mean and 95 % Student-t half-width of `a − b` over paired samples (NaN half-width
/// below two pairs).
///
/// ```
/// use hiirs_study::reproduce::claims::models::paired_difference;
/// let (mean, half) = paired_difference(&[2.0, 3.0, 4.0], &[1.0, 2.0, 2.5]);
/// assert!((mean - 1.1666666666666667).abs() < 1e-12 && half > 0.0);
/// ```
pub fn paired_difference(a: &[f64], b: &[f64]) -> (f64, f64) {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let n = d.len();
    let mean = d.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, f64::NAN);
    }
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    (mean, student_t975(n - 1) * (var / n as f64).sqrt())
}

/// The per-seed values of one index.
fn per_seed(f: &NonlinearFigures, index: Index) -> Vec<f64> {
    f.per_seed.iter().map(|s| figure(s, index)).collect()
}

/// `value ± half` as evidence parts.
fn plus_minus(value: f64, half: f64) -> Vec<Part> {
    vec![Part::Number(value), text(" ± "), Part::Number(half)]
}

/// The unit of an index after a number ("" for J1).
fn unit(index: Index) -> &'static str {
    match index {
        Index::RoadHolding => " N",
        Index::HarvestedPower => " W",
        _ => "",
    }
}

/// Whether an optimum's prediction of its objective lies within the interval of its
/// nonlinear mean (`None` when it was not simulated).
pub fn holds(o: &ModelOptimum) -> Option<bool> {
    let n = o.nonlinear.as_ref()?;
    let predicted = figure(&o.prediction(), o.objective);
    Some((predicted - figure(&n.mean, o.objective)).abs() <= figure(&n.half_width, o.objective))
}

fn holds_claim(o: &ModelOptimum) -> Option<Claim> {
    let n = o.nonlinear.as_ref()?;
    let (j, u) = (o.objective.symbol(), unit(o.objective));
    let predicted = figure(&o.prediction(), o.objective);
    let mean = figure(&n.mean, o.objective);
    let mut ours = vec![text(format!("{j} predicted ")), Part::Number(predicted)];
    ours.push(text(format!("{u}, nonlinear ")));
    ours.extend(plus_minus(mean, figure(&n.half_width, o.objective)));
    ours.push(text(format!("{u} (gap ")));
    ours.push(Part::Percent((mean - predicted) / predicted));
    ours.push(text(")"));
    Some(claim(
        &format!("{}-{}-optimum-holds", o.model.name(), j.to_lowercase()),
        &format!(
            "The HIIRS {j} optimum found with the {} model keeps its predicted {j} under the nonlinear model (within the 95 % interval of the nonlinear mean).",
            o.model.name()
        ),
        ours,
        holds(o)?,
    ))
}

/// The nonlinear figures of both models' optima of `objective`.
fn both(c: &ModelComparison, objective: Index) -> Option<[&NonlinearFigures; 2]> {
    let of = |m| c.optimum(objective, m)?.nonlinear.as_ref();
    Some([of(HiirsModel::Linear)?, of(HiirsModel::Equivalent)?])
}

fn beats_claim(c: &ModelComparison, objective: Index) -> Option<Claim> {
    let [linear, equivalent] = both(c, objective)?;
    let (j, u) = (objective.symbol(), unit(objective));
    let mean = |f: &NonlinearFigures| figure(&f.mean, objective);
    let half = |f: &NonlinearFigures| figure(&f.half_width, objective);
    let (d, hd) = paired_difference(
        &per_seed(equivalent, objective),
        &per_seed(linear, objective),
    );
    let mut ours = vec![text(format!("nonlinear {j}: equivalent-model optimum "))];
    ours.extend(plus_minus(mean(equivalent), half(equivalent)));
    ours.push(text(format!("{u}, linear-model optimum ")));
    ours.extend(plus_minus(mean(linear), half(linear)));
    ours.push(text(format!("{u}; paired difference ")));
    ours.extend(plus_minus(d, hd));
    ours.push(text(u));
    Some(claim(
        &format!("equivalent-{}-optimum-beats-linear", j.to_lowercase()),
        &format!(
            "Judged by the nonlinear model, the HIIRS {j} optimum found with the equivalent model has a lower {j} than the one found with the linear model (their difference over the same roads below zero by more than its 95 % interval)."
        ),
        ours,
        d + hd < 0.0,
    ))
}

/// The rank (1 = best) of `value` among `value` and `others` (lower is better).
fn rank(value: f64, others: &[f64]) -> usize {
    1 + others.iter().filter(|&&o| o < value).count()
}

fn ordinal(n: usize) -> &'static str {
    ["1st", "2nd", "3rd"]
        .get(n.wrapping_sub(1))
        .copied()
        .unwrap_or("last")
}

fn ranking_claim(c: &ModelComparison, objective: Index, what: &str) -> Option<Claim> {
    let [linear, equivalent] = both(c, objective)?;
    let rival = |k| Some(figure(&c.rival(k, objective)?.nonlinear.mean, objective));
    let rivals = [rival(SuspensionKind::Ts)?, rival(SuspensionKind::Arb)?];
    let (e, l) = (
        figure(&equivalent.mean, objective),
        figure(&linear.mean, objective),
    );
    let (j, u) = (objective.symbol(), unit(objective));
    let (re, rl) = (rank(e, &rivals), rank(l, &rivals));
    let mut ours = vec![
        text(format!("{j} (nonlinear): HIIRS, equivalent-model optimum ")),
        Part::Number(e),
    ];
    for (name, v) in [
        ("HIIRS, linear-model optimum", l),
        ("TS", rivals[0]),
        ("ARB", rivals[1]),
    ] {
        ours.push(text(format!("{u}, {name} ")));
        ours.push(Part::Number(v));
    }
    ours.push(text(format!(
        "{u}; the HIIRS ranks {} of three ({} with the linear-model optimum: the ranking {})",
        ordinal(re),
        ordinal(rl),
        if re == rl {
            "does not change"
        } else {
            "changes"
        }
    )));
    Some(claim(
        &format!("equivalent-hiirs-best-{}", what.replace(' ', "-")),
        &format!(
            "Judged by the nonlinear model, the HIIRS optimised with the equivalent model has better {what} than the optimised TS and ARB."
        ),
        ours,
        re == 1,
    ))
}

fn front_claim(c: &ModelComparison) -> Option<Claim> {
    let [linear, equivalent] = [HiirsModel::Linear, HiirsModel::Equivalent].map(|m| c.front(m));
    let (linear, equivalent) = (linear?, equivalent?);
    let mut ours = Vec::new();
    for (k, f) in [linear, equivalent].into_iter().enumerate() {
        let v = &f.verification;
        let kept = v.designs.iter().filter(|d| d.non_dominated).count();
        ours.push(text(format!(
            "{}front of the {} model: hypervolume ",
            if k == 0 { "" } else { "; " },
            f.model.name()
        )));
        ours.push(Part::Fixed {
            value: v.hypervolume.model,
            decimals: 4,
        });
        ours.push(text(" by its model, "));
        ours.push(Part::Fixed {
            value: v.hypervolume.nonlinear,
            decimals: 4,
        });
        ours.push(text(format!(
            " nonlinear, {kept} of {} designs non-dominated nonlinearly",
            v.designs.len()
        )));
    }
    let (hl, he) = (
        linear.verification.hypervolume.nonlinear,
        equivalent.verification.hypervolume.nonlinear,
    );
    Some(claim(
        "equivalent-front-larger-nonlinear-hypervolume",
        "Judged by the nonlinear model, the front found with the equivalent model covers a larger hypervolume than the one found with the linear model.",
        ours,
        he > hl,
    ))
}

/// The verdicts on the HIIRS under both models (empty when the run did not compute them).
pub fn model_claims(r: &Results) -> Vec<Claim> {
    let Some(c) = &r.models else {
        return Vec::new();
    };
    let mut claims: Vec<Claim> = OBJECTIVES
        .iter()
        .flat_map(|&o| [HiirsModel::Equivalent, HiirsModel::Linear].map(|m| (o, m)))
        .filter_map(|(o, m)| holds_claim(c.optimum(o, m)?))
        .collect();
    claims.extend(beats_claim(c, Index::RideComfort));
    claims.extend(beats_claim(c, Index::RoadHolding));
    claims.extend(ranking_claim(c, Index::RideComfort, "ride comfort"));
    claims.extend(ranking_claim(c, Index::RoadHolding, "road holding"));
    claims.extend(front_claim(c));
    claims
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_paired_difference_removes_the_common_road() {
        // The same roads move both designs alike: the difference is exact, its interval 0.
        let b = [1.0, 1.5, 0.7, 1.2];
        let a: Vec<f64> = b.iter().map(|x| x - 0.1).collect();
        let (d, h) = paired_difference(&a, &b);
        assert!((d + 0.1).abs() < 1e-12 && h < 1e-12, "{d} {h}");
        // Two pairs: t(1) = 12.706 times the standard error.
        let (d, h) = paired_difference(&[1.0, 3.0], &[0.0, 0.0]);
        assert!(
            (d - 2.0).abs() < 1e-12 && (h - 12.706).abs() < 1e-3,
            "{d} {h}"
        );
    }

    #[test]
    fn ranks_count_the_better_rivals() {
        assert_eq!(rank(1.0, &[2.0, 3.0]), 1);
        assert_eq!(rank(2.5, &[2.0, 3.0]), 2);
        assert_eq!(rank(4.0, &[2.0, 3.0]), 3);
        assert_eq!(ordinal(2), "2nd");
    }
}
