//! The roll gradient as an objective and a constraint (`hiirs optimize --objective
//! roll_gradient`, `--constraint roll_gradient<=VALUE`, docs/model.md §11): a ride-comfort
//! optimum held to a roll stiffness, and a bound no design can meet said so.

use hiirs_config::Config;
use hiirs_study::optimize::{self, OptimizeSettings};
use hiirs_study::{Index, Silent, SuspensionKind};

fn small(kind: SuspensionKind, objective: Index) -> OptimizeSettings {
    let mut settings = OptimizeSettings::paper(kind, objective);
    settings.population = 16;
    settings.generations = 8;
    settings
}

/// The ARB's ride-comfort optimum softens the bar; held to a roll gradient below the free
/// optimum's, the best design meets the bound at a stiffer bar and a worse ride.
#[test]
fn a_ride_comfort_optimum_held_to_a_roll_gradient_meets_it() {
    let base = Config::default();
    let free = optimize::run(
        &base,
        &small(SuspensionKind::Arb, Index::RideComfort),
        &Silent,
    )
    .unwrap();
    let stiffest = optimize::run(
        &base,
        &small(SuspensionKind::Arb, Index::RollGradient),
        &Silent,
    )
    .unwrap();
    let (g_free, g_min) = (
        free.best.indices.roll_gradient,
        stiffest.best.indices.roll_gradient,
    );
    assert!(g_min < g_free, "{g_min} {g_free}");
    let bound = 0.5 * (g_free + g_min);
    let mut settings = small(SuspensionKind::Arb, Index::RideComfort);
    settings.constraints = vec![format!("roll_gradient<={bound}").parse().unwrap()];
    let held = optimize::run(&base, &settings, &Silent).unwrap();
    assert!(held.feasibility.feasible);
    let g = held.best.indices.roll_gradient;
    assert!(g <= bound, "{g} > {bound}");
    assert!(held.best.indices.ride_comfort >= free.best.indices.ride_comfort);
    // The roll gradient is the model's own.
    let mut config = base.clone();
    for (key, value) in &held.best.design {
        config.set_value(key, *value).unwrap();
    }
    let car = config.half_car(SuspensionKind::Arb).unwrap();
    assert_eq!(car.roll_gradient().unwrap(), g);
}

/// The TS's damper does not change its roll stiffness: a bound below its springs' roll
/// gradient is met by no design, and the report says so.
#[test]
fn a_roll_gradient_no_damper_reaches_is_infeasible() {
    let base = Config::default();
    let g = base
        .half_car(SuspensionKind::Ts)
        .unwrap()
        .roll_gradient()
        .unwrap();
    let mut settings = small(SuspensionKind::Ts, Index::RideComfort);
    settings.constraints = vec![format!("roll_gradient<={}", 0.9 * g).parse().unwrap()];
    let report = optimize::run(&base, &settings, &Silent).unwrap();
    assert!(!report.feasibility.feasible);
    let e = report.feasibility.shortfall(&settings.constraints).unwrap();
    assert!(e.to_string().contains("roll_gradient<="), "{e}");
    assert!(!e.is_input());
}
