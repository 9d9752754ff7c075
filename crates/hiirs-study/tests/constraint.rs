//! Constraints on indices (`--constraint pressure_margin>=VALUE`): parsing, the sign of the
//! violation, and a constrained GA whose best design keeps the bound where the free one does
//! not.

use hiirs_config::Config;
use hiirs_study::constraint::{IndexConstraint, Relation};
use hiirs_study::optimize::{self, OptimizeSettings};
use hiirs_study::{Index, Silent, SuspensionKind};

#[test]
fn constraints_parse_and_refuse_bad_text() {
    let c: IndexConstraint = "pressure_margin>=2e5".parse().unwrap();
    assert_eq!(c.index, Index::PressureMargin);
    assert_eq!(c.relation, Relation::AtLeast);
    assert_eq!(c.value, 2e5);
    let c: IndexConstraint = "road_holding<=3000".parse().unwrap();
    assert_eq!(
        (c.index, c.relation),
        (Index::RoadHolding, Relation::AtMost)
    );
    for bad in [
        "pressure_margin=1",
        "foo>=1",
        "road_holding<=nan",
        "ride_comfort>=",
    ] {
        let e = bad.parse::<IndexConstraint>().unwrap_err();
        assert!(e.is_input() && e.to_string().contains(bad), "{bad}: {e}");
    }
}

#[test]
fn the_violation_is_positive_exactly_when_the_bound_is_broken() {
    let base = Config::default();
    let i = hiirs_study::design::evaluate(&base, SuspensionKind::Hiirs).unwrap();
    let margin = i.pressure_margin;
    for (value, holds) in [(margin - 1.0, true), (margin + 1.0, false)] {
        let c = IndexConstraint {
            index: Index::PressureMargin,
            relation: Relation::AtLeast,
            value,
        };
        assert_eq!(c.holds(&i), holds);
        assert_eq!(c.violation(&i) > 0.0, !holds);
    }
    let c = IndexConstraint {
        index: Index::RideComfort,
        relation: Relation::AtMost,
        value: i.ride_comfort + 0.1,
    };
    assert!(c.holds(&i));
}

#[test]
fn a_constrained_ga_keeps_the_pressure_margin() {
    let base = Config::default();
    let mut settings = OptimizeSettings::paper(SuspensionKind::Hiirs, Index::RideComfort);
    settings.population = 16;
    settings.generations = 8;
    let free = optimize::run(&base, &settings, &Silent).unwrap();
    // The J1 optimum loses its margin (docs/nonlinear.md); ask for a positive one.
    assert!(
        free.best.indices.pressure_margin < 0.0,
        "{}",
        free.best.indices.pressure_margin
    );
    settings.constraints = vec!["pressure_margin>=0".parse().unwrap()];
    let kept = optimize::run(&base, &settings, &Silent).unwrap();
    assert!(
        kept.best.indices.pressure_margin >= 0.0,
        "{}",
        kept.best.indices.pressure_margin
    );
    assert!(kept.best.indices.ride_comfort >= free.best.indices.ride_comfort);
}

#[test]
fn a_chamber_constraint_on_a_car_without_chambers_is_refused() {
    let mut settings = OptimizeSettings::paper(SuspensionKind::Ts, Index::RideComfort);
    settings.constraints = vec!["pressure_margin>=0".parse().unwrap()];
    let e = optimize::run(&Config::default(), &settings, &Silent).unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("pressure_margin"),
        "{e}"
    );
}
