//! The motor's mean flow, the equivalent-linear model against the nonlinear one, and what the
//! chambers' lost motion would leave of it (docs/nonlinear.md, "The equivalent-linear model
//! against the nonlinear model": J3 on the sound designs).
//!
//! `cargo run --release -p hiirs-sim --example motor_flow -- [variant] [seeds] [seconds]`,
//! variant `default` or `high` (the system pressure 10 MPa, pre-charges 6.7 MPa, where no
//! chamber comes near the cavitation floor), optionally with `,nocrack` (no cracking
//! pressure), `,separate` (one motor per side), `,shortpipe` (0.5 m pipes instead of 3.7 m),
//! `,pipeinchamber` (0.5 m pipes, the rest of their volume added to the chambers) and
//! `,viscous` (an oil 30 times as viscous, which damps the pipes' ringing); defaults
//! `high,nocrack 4 240`, after a 30 s warm-up.
//!
//! For the nonlinear runs: the mean motor flow and its variance, the strokes' rectified flow
//! `Σ A_i E|v|` (every stroke delivered whole), and the flow an ideal rectifier would deliver
//! if each chamber had to be compressed from the LP manifold's recorded pressure to the HP
//! manifold's before it delivered, and expanded back before it drew (the play operator on the
//! chamber's volume, of width the compliance of the chamber and its pipe times the pressure
//! difference), and the same from the strokes' spectral moments by Dirlik's rainflow ranges.
//! For the equivalent model: its strokes (its strut velocities integrated over the band,
//! Gaussian), its mean motor flow `A_s Σ E|v|` of the delivered velocity and their ratio, and
//! the mean flow's share of J3.

use hiirs_model::{EquivalentStrut, HalfCar, HiirsParams, Suspension, VehicleParams};
use hiirs_sim::{simulate, InputSpec, NonlinearParams, Record, Scenario};
use hiirs_spectra::{Band, Evaluator, RoadParams, RoadSpectrum};

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn variance(x: &[f64]) -> f64 {
    let m = mean(x);
    x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / x.len() as f64
}

/// The design and circuit of a variant name.
fn variant(name: &str) -> Result<(HiirsParams, NonlinearParams), String> {
    let mut h = HiirsParams::default();
    let mut nl = NonlinearParams::default();
    for part in name.split(',') {
        match part {
            "default" => {}
            "high" => {
                h.system_pressure = 1e7;
                h.hp_precharge_pressure = 6.7e6;
                h.lp_precharge_pressure = 6.7e6;
            }
            "nocrack" => nl.cracking_pressure = 0.0,
            "shortpipe" => h.pipe_length = 0.5,
            "separate" => nl.shared_motor = 0.0,
            "viscous" => h.kinematic_viscosity *= 30.0,
            "pipeinchamber" => {
                h.chamber_length += h.pipe_area() * (h.pipe_length - 0.5) / h.piston_area();
                h.pipe_length = 0.5;
            }
            other => return Err(format!("unknown variant part {other:?}")),
        }
    }
    nl.warmup = 30.0;
    Ok((h, nl))
}

/// The compliance of a chamber of piston area `area` with its whole pipe, m³/Pa, at the mean
/// of the record's manifold pressures.
fn chamber_compliance(
    record: &Record,
    h: &HiirsParams,
    nl: &NonlinearParams,
) -> impl Fn(f64) -> f64 {
    let [hp, lp] = &record.manifold_pressure;
    let compressibility = nl
        .circuit()
        .compressibility(h.bulk_modulus, 0.5 * (mean(hp) + mean(lp)));
    let (chamber_length, pipe) = (h.chamber_length, h.pipe_area() * h.pipe_length);
    move |area| (area * chamber_length + pipe) * compressibility
}

/// The mean flow into the HP manifold of ideal check valves behind chambers that must be
/// compressed to the HP pressure before they deliver and expanded to the LP pressure before
/// they draw: per chamber the play operator on its volume `A_i x` between `−C p_H` and
/// `−C p_L` (`C` its own and its pipe's compliance at the manifolds' mean pressure), half its
/// output's total variation a unit of time, summed over the chambers.
fn lost_motion_flow(record: &Record, h: &HiirsParams, nl: &NonlinearParams) -> f64 {
    let [hp, lp] = &record.manifold_pressure;
    let compliance_of = chamber_compliance(record, h, nl);
    let mut variation = 0.0;
    for x in &record.compression {
        for area in [h.piston_area(), h.annulus_area()] {
            let compliance = compliance_of(area);
            let mut delivered = area * x[0] - compliance * lp[0];
            for i in 1..x.len() {
                let volume = area * x[i];
                let next = delivered
                    .max(volume - compliance * hp[i])
                    .min(volume - compliance * lp[i]);
                variation += (next - delivered).abs();
                delivered = next;
            }
        }
    }
    let span = record.time[record.time.len() - 1] - record.time[0];
    0.5 * variation / span
}

/// The share `E[(S − b)⁺]/E[S]` of a Gaussian process's rainflow ranges `S` left after each
/// loses `b`, from Dirlik's range density (T. Dirlik, *Application of computers in fatigue
/// analysis*, PhD thesis, University of Warwick, 1985) of the spectral moments
/// `m = [m0, m1, m2, m4]`: a play operator of width `b` passes that share of its input's
/// variation, each closed cycle of range `S` becoming one of `(S − b)⁺`.
fn ranges_share(m: [f64; 4], b: f64) -> f64 {
    use hiirs_model::gaussian::normal_cdf;
    use std::f64::consts::PI;
    let [m0, m1, m2, m4] = m;
    let xm = m1 / m0 * (m2 / m4).sqrt();
    let g = m2 / (m0 * m4).sqrt();
    let d1 = 2.0 * (xm - g * g) / (1.0 + g * g);
    let r = (g - xm - d1 * d1) / (1.0 - g - d1 + d1 * d1);
    let d2 = (1.0 - g - d1 + d1 * d1) / (1.0 - r);
    let d3 = 1.0 - d1 - d2;
    let q = 1.25 * (g - d3 - d2 * r) / d1;
    // Ranges in units of 2√m0: an exponential of mean Q, Rayleighs of scales R and 1, whose
    // excesses over β are Q e^{−β/Q} and σ√(2π)(1 − Φ(β/σ)).
    let beta = b / (2.0 * m0.sqrt());
    let excess = d1 * q * (-beta / q).exp()
        + (2.0 * PI).sqrt() * (d2 * r * normal_cdf(-beta / r) + d3 * normal_cdf(-beta));
    let whole = d1 * q + (d2 * r + d3) * (0.5 * PI).sqrt();
    excess / whole
}

/// Spectral moments `m0, m1, m2, m4` (angular frequency) of `x` sampled at `fs`, mean removed.
fn moments(x: &[f64], fs: f64) -> [f64; 4] {
    let average = mean(x);
    let centred: Vec<f64> = x.iter().map(|v| v - average).collect();
    let (freq, psd) = hiirs_spectra::synthesis::periodogram(&centred, fs);
    let df = fs / x.len() as f64;
    let mut m = [0.0; 4];
    for (f, g) in freq.iter().zip(&psd) {
        let w = 2.0 * std::f64::consts::PI * f;
        for (k, power) in [0, 1, 2, 4].into_iter().enumerate() {
            m[k] += w.powi(power) * g * df;
        }
    }
    m
}

/// [`lost_motion_flow`] from the strokes' spectra alone: each chamber's mean delivered flow
/// `A_i E|v|/2` times the share of its rainflow ranges left after the lost motion
/// `C ΔP/A_i` of the mean pressure difference ([`ranges_share`]), as a frequency-domain
/// model could compute it from Gaussian strut displacements.
fn ranges_flow(record: &Record, h: &HiirsParams, nl: &NonlinearParams) -> f64 {
    let [hp, lp] = &record.manifold_pressure;
    let (compliance_of, difference) = (chamber_compliance(record, h, nl), mean(hp) - mean(lp));
    let rate = 1.0 / (record.time[1] - record.time[0]);
    let mut flow = 0.0;
    for x in &record.compression {
        let m = moments(x, rate);
        let mean_abs_velocity = (2.0 * m[2] / std::f64::consts::PI).sqrt();
        for area in [h.piston_area(), h.annulus_area()] {
            let lost = compliance_of(area) * difference / area;
            flow += 0.5 * area * mean_abs_velocity * ranges_share(m, lost);
        }
    }
    flow
}

/// The equivalent car's strokes `A_s Σ E|v|` (its struts' whole velocity, Gaussian) and the
/// same of the delivered velocity, m³/s, by a trapezoidal rule on 20,000 log-spaced
/// frequencies across the band.
fn equivalent_strokes(
    vehicle: &VehicleParams,
    h: &HiirsParams,
    strut: EquivalentStrut,
) -> [f64; 2] {
    let road = RoadSpectrum::new(RoadParams::default()).unwrap();
    let band = Band::default();
    let car = HalfCar::with_equivalent(*vehicle, *h, strut).unwrap();
    let strut = car.equivalent().expect("the car's equivalent struts");
    let n = 20_000;
    let ratio = (band.f_max / band.f_min).ln() / (n - 1) as f64;
    let (mut whole, mut delivered, mut last) = (0.0, 0.0, None::<(f64, f64, f64)>);
    for k in 0..n {
        let f = band.f_min * (ratio * k as f64).exp();
        let omega = 2.0 * std::f64::consts::PI * f;
        let (sd, sx) = road.psd(f);
        let (plus, minus) = ((sd + sx) * 0.5, (sd - sx) * 0.5);
        let [v_b, v_r] = car.modal_response_with(omega, None).unwrap().strut_velocity;
        let [d_b, d_r] = strut.delivered(omega);
        let a = plus * v_b.norm_sqr() + minus * v_r.norm_sqr();
        let b = plus * (v_b * d_b).norm_sqr() + minus * (v_r * d_r).norm_sqr();
        if let Some((f0, a0, b0)) = last {
            whole += 0.5 * (a + a0) * (f - f0);
            delivered += 0.5 * (b + b0) * (f - f0);
        }
        last = Some((f, a, b));
    }
    let a_s = 0.5 * (h.piston_area() + h.annulus_area());
    let mean_abs = |variance: f64| (2.0 * variance / std::f64::consts::PI).sqrt();
    [2.0 * a_s * mean_abs(whole), 2.0 * a_s * mean_abs(delivered)]
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("high,nocrack", String::as_str);
    let parse = |i: usize, default: f64| args.get(i).map_or(Ok(default), |a| a.parse::<f64>());
    let (Ok(seeds), Ok(seconds)) = (parse(1, 4.0), parse(2, 240.0)) else {
        eprintln!("usage: motor_flow [variant] [seeds] [seconds]");
        std::process::exit(2);
    };
    let (h, nl) = variant(name).unwrap_or_else(|e| {
        eprintln!("motor_flow: {e}");
        std::process::exit(2);
    });
    let vehicle = VehicleParams::default();
    let evaluator = Evaluator::new(RoadParams::default(), Band::default(), 1e-4).unwrap();
    let (strut, eq) = evaluator
        .equivalent_strut(&vehicle, &h, &nl.circuit())
        .unwrap();
    let [whole, delivered] = equivalent_strokes(&vehicle, &h, strut);
    println!(
        "{name}, equivalent: strokes {whole:.4e} m³/s, delivered {delivered:.4e} (share {:.3})",
        delivered / whole
    );
    let circuits = if nl.shared_motor > 0.5 { 1.0 } else { 2.0 };
    let q_eq = eq.operating_point.motor_flow;
    println!(
        "{name}, equivalent: mean motor flow {q_eq:.4e} m³/s a circuit, J3 {:.2} W of which the \
         mean flow {:.2} W",
        eq.indices.harvested_power,
        circuits * h.power_gain() * q_eq * q_eq
    );
    let flow_per_speed =
        h.motor_displacement / (2.0 * std::f64::consts::PI * h.volumetric_efficiency);
    let a_s = 0.5 * (h.piston_area() + h.annulus_area());
    for seed in 2023..2023 + seeds as u64 {
        let mut s = Scenario::new(vehicle, Suspension::Hiirs(h), InputSpec::Road);
        (s.seed, s.duration, s.nonlinear) = (seed, seconds, nl);
        let run = simulate(&s, None).unwrap();
        let record = &run.record;
        let flow: Vec<f64> = record
            .motor_speed
            .iter()
            .map(|w| w * flow_per_speed)
            .collect();
        let dt = record.time[1] - record.time[0];
        let strokes: f64 = record
            .compression
            .iter()
            .map(|x| a_s * x.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / dt)
            .sum::<f64>()
            / (record.time.len() - 1) as f64;
        println!(
            "seed {seed}: J3 {:.2} W, mean motor flow {:.4e} m³/s (variance {:.3e}), strokes \
             {strokes:.4e}, lost motion {:.4e}, by Dirlik's ranges {:.4e}",
            run.indices.harvested_power,
            mean(&flow),
            variance(&flow),
            lost_motion_flow(record, &h, &nl),
            ranges_flow(record, &h, &nl)
        );
    }
}
