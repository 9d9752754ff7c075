use hiirs_model::PassiveFamily;
use hiirs_study::passive_limit::{passive_limit, PassiveLimitSettings};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let family = if args[1] == "modal" {
        PassiveFamily::Modal
    } else {
        PassiveFamily::PerSide
    };
    let branches: usize = args[2].parse().unwrap();
    let population: usize = args[3].parse().unwrap();
    let generations: usize = args[4].parse().unwrap();
    let config = hiirs_config::Config::default();
    let t = std::time::Instant::now();
    let limit = passive_limit(
        &config,
        &PassiveLimitSettings {
            family,
            branches,
            population,
            generations,
            seed: std::env::var("SEED")
                .map(|s| s.parse().unwrap())
                .unwrap_or(2023),
            restarts: std::env::var("RESTARTS")
                .map(|s| s.parse().unwrap())
                .unwrap_or(4),
            polish_evaluations: std::env::var("POLISH")
                .map(|s| s.parse().unwrap())
                .unwrap_or(1500),
            ..Default::default()
        },
    )
    .unwrap();
    println!(
        "{} s, front {}",
        t.elapsed().as_secs_f64(),
        limit.front.len()
    );
    println!("least J2 {:.1}", limit.least_road_holding);
    for c in &limit.best_ride_comfort_at {
        println!("cap {:.1} J1 {:?}", c.road_holding_max, c.ride_comfort);
    }
    if std::env::var("SHOW").is_ok() {
        let p = limit
            .front
            .iter()
            .min_by(|a, b| {
                (a.indices.road_holding - 2935.3)
                    .abs()
                    .total_cmp(&(b.indices.road_holding - 2935.3).abs())
            })
            .unwrap();
        println!(
            "{:.4} {:.1} {:?}",
            p.indices.ride_comfort, p.indices.road_holding, p.network
        );
        println!(
            "bounce {:.4} roll {:.4}",
            p.indices.bounce_acceleration, p.indices.roll_acceleration
        );
    }
    for (j1, j2) in [
        (0.7938, 2935.3),
        (1.2236, 2172.2),
        (0.8294, 2600.0),
        (0.95, 2353.7),
        (0.9494, 2393.6),
    ] {
        println!("{j1} {j2}: {:?}", limit.place(j1, j2));
    }
}
#[allow(dead_code)]
fn unused() {}
