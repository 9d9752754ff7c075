//! What the commands run: `hiirs simulate --suspension hiirs|ts --duration 60` (class C road
//! at 36 km/h, 6 s warm-up, seed 2023, records at the output rate, indices and energy
//! balance), a 5 cm single-side bump, and the seeds of `hiirs simulate --compare` (8 seeds,
//! 60 s each, in parallel on all cores).

use criterion::{criterion_group, criterion_main, Criterion};
use hiirs_model::{HiirsParams, Suspension, TraditionalParams, VehicleParams};
use hiirs_sim::{compare_one, simulate, CompareOptions, InputSpec, NonlinearParams, Scenario};
use hiirs_spectra::synthesis::Tracks;
use hiirs_spectra::{Band, RoadParams};

fn suspensions() -> [(&'static str, Suspension); 2] {
    [
        ("hiirs", Suspension::Hiirs(HiirsParams::default())),
        ("ts", Suspension::Traditional(TraditionalParams::default())),
    ]
}

fn road(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate_command_60s_class_c_36kmh");
    group.sample_size(10);
    for (name, suspension) in suspensions() {
        let mut s = Scenario::new(VehicleParams::default(), suspension, InputSpec::Road);
        s.duration = 60.0;
        s.seed = 2023;
        group.bench_function(name, |b| b.iter(|| simulate(&s, None).unwrap()));
    }
    group.finish();
}

fn bump(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulate_bump_5cm_left_2s");
    group.sample_size(10);
    let input = InputSpec::Bump {
        height: 0.05,
        length: 1.0,
        tracks: Tracks::Left,
    };
    for (name, suspension) in suspensions() {
        let mut s = Scenario::new(VehicleParams::default(), suspension, input);
        s.duration = 2.0;
        group.bench_function(name, |b| b.iter(|| simulate(&s, None).unwrap()));
    }
    group.finish();
}

fn compare_seeds(c: &mut Criterion) {
    let mut group = c.benchmark_group("compare_8_seeds_60s");
    group.sample_size(10);
    let options = CompareOptions {
        seeds: 8,
        first_seed: 2023,
        duration: 60.0,
        tolerance: 1e-6,
    };
    for (name, suspension) in suspensions() {
        group.bench_function(name, |b| {
            b.iter(|| {
                compare_one(
                    &VehicleParams::default(),
                    &suspension,
                    &RoadParams::default(),
                    &Band::default(),
                    &NonlinearParams::default(),
                    &options,
                    None,
                )
                .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, road, bump, compare_seeds);
criterion_main!(benches);
