//! Builds the report's sections from the results: every comparison against [`paper`], every
//! caption and every conclusion is computed here, none is hard-coded.

use hiirs_config::key_spec;
use hiirs_config::ParamValue;
use hiirs_model::SuspensionKind;
use hiirs_spectra::{Indices, ResponseSpectra};

use hiirs_study::paper;
use hiirs_study::reproduce::claims::{self, Claim, Part};
use hiirs_study::reproduce::{Design, Results, ARB_KEYS, TS_KEY};
use hiirs_study::sensitivity::short_name;
use hiirs_study::stats::Correlation;
use hiirs_study::{Index, StudyError};

use crate::chart::{
    cumulative_shares, grouped_bars, scatter2d, scatter3d, BarChart, Chart, Series,
    SeriesLabelPosition,
};
use crate::doc::{Block, Cell, Document, Figure, Section, Table};
use crate::format::{frequency_hz as hz, number as num, paper_number as paper_num};

type Named = (String, ResponseSpectra);

/// MODEL.md §6: the parameters the paper does not give, with their pinned defaults.
pub const MODEL_DEFAULTS: [(&str, f64); 15] = [
    ("hiirs.rod_diameter_ratio", 0.4),
    ("hiirs.chamber_length", 0.075),
    ("hiirs.pipe_length", 3.7),
    ("hiirs.fluid_density", 870.0),
    ("hiirs.bulk_modulus", 3.0e8),
    ("hiirs.kinematic_viscosity", 3.2e-5),
    ("hiirs.check_valve_resistance", 1.1e9),
    ("hiirs.accumulator_valve_resistance", 3.4e9),
    ("hiirs.polytropic_index", 1.4),
    ("hiirs.volumetric_efficiency", 0.9),
    ("hiirs.mechanical_efficiency", 0.9),
    ("hiirs.rotor_inertia", 2.5e-5),
    ("hiirs.emf_constant", 0.71),
    ("hiirs.torque_constant", 0.71),
    ("hiirs.internal_resistance", 0.28),
];

/// The decisions of MODEL.md where it departs from, or fills in, the paper.
pub const DECISIONS: [&str; 10] = [
    "M, K, C are built from the strut geometry: the paper's K[2,2] reads k_sr + k_sl, it must be k_sr + k_tr (MODEL.md §1).",
    "The anti-roll bar mount distance l_a, which the paper never gives, is 1.25 m (MODEL.md §1).",
    "The road cross-spectrum uses the modified Bessel function of the second kind K_w; the road class C roughness is c = 2.56e-6 (MODEL.md §2).",
    "The tables' bounce and roll acceleration RMS values are the frequency-weighted RMS values (MODEL.md §3).",
    "The matrix printed as Eq. 4 is the admittance; the impedance Z of Eq. 8 is its inverse; the paper's Z_A is −Z_gas in its own sign convention (MODEL.md §4).",
    "J3 is k_P times the mean-square motor flow of the shared, rectified motor (E[(|Q_l| + |Q_r|)^2] for jointly Gaussian flows); the printed \"average flow\" is dimensionally wrong (MODEL.md §5).",
    "Hydraulic parameters the paper does not give are the MODEL.md §6 defaults listed below, fitted to the paper's HIIRS results; they are assumptions.",
    "Table 5's \"Initial\" column is inconsistent with its optimised columns; the model is not tuned to it (MODEL.md §7).",
    "Table 6's optimal k_a = 7.59e4 lies outside its own range [1e4, 5e4]; our ARB searches keep to the range.",
    "Single-objective optima: the paper's GA (hiirs optimize, seeded), its best design polished by a compass search; the front: NSGA-II (hiirs pareto, seeded). The resistance R, whose range spans decades, is searched in log space.",
];

fn para(text: impl Into<String>) -> Block {
    Block::Paragraph(text.into())
}

fn figure(id: &str, caption: String, svg: String) -> Block {
    Block::Figure(Figure {
        id: id.into(),
        caption,
        svg,
    })
}

fn yes(agree: bool) -> &'static str {
    if agree {
        "agrees"
    } else {
        "does not agree"
    }
}

/// Peaks `(frequency, value)` of a curve within `[lo, hi]`: local maxima standing at
/// least 5 % above the lower of the valleys that separate them from their neighbours, and
/// at least 1e-3 of the largest value in the band.
pub fn peaks(f: &[f64], y: &[f64], lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let n = f.len().min(y.len());
    let band: Vec<usize> = (0..n).filter(|&k| f[k] >= lo && f[k] <= hi).collect();
    if band.len() < 3 {
        return Vec::new();
    }
    let top = band.iter().map(|&k| y[k]).fold(0.0f64, f64::max);
    let maxima: Vec<usize> = band
        .windows(3)
        .filter(|w| y[w[1]] > y[w[0]] && y[w[1]] >= y[w[2]])
        .map(|w| w[1])
        .collect();
    let first = band[0];
    let last = *band.last().expect("non-empty");
    let min_between = |a: usize, b: usize| (a..=b).map(|k| y[k]).fold(f64::INFINITY, f64::min);
    maxima
        .iter()
        .enumerate()
        .filter(|&(i, &k)| {
            let left = min_between(if i == 0 { first } else { maxima[i - 1] }, k);
            let right = min_between(
                k,
                if i + 1 == maxima.len() {
                    last
                } else {
                    maxima[i + 1]
                },
            );
            let valley = left.max(right);
            y[k] >= 1e-3 * top && y[k] >= 1.05 * valley
        })
        .map(|(_, &k)| (f[k], y[k]))
        .collect()
}

fn peak_list(p: &[(f64, f64)]) -> String {
    if p.is_empty() {
        return "none".into();
    }
    p.iter()
        .map(|(f, _)| format!("{f:.2}"))
        .collect::<Vec<_>>()
        .join(", ")
        + " Hz"
}

fn overlay(
    title: &str,
    y_label: &str,
    spectra: &[Named],
    pick: fn(&ResponseSpectra) -> &Vec<f64>,
    log_y: bool,
) -> Result<String, StudyError> {
    spectra
        .iter()
        .fold(
            Chart::lines(title, "frequency, Hz", y_label).log(true, log_y),
            |chart, (name, s)| chart.with(Series::new(name.clone(), &s.frequency, pick(s))),
        )
        .to_svg()
}

fn find<'a>(spectra: &'a [Named], name: &str) -> &'a ResponseSpectra {
    &spectra
        .iter()
        .find(|(n, _)| n == name)
        .expect("spectrum computed")
        .1
}

fn improvement(ours: f64, reference: f64) -> f64 {
    100.0 * (1.0 - ours / reference)
}

/// The whole document.
pub fn document(r: &Results) -> Result<Document, StudyError> {
    let mut sections = vec![
        initial_section(r),
        sensitivity_section(r)?,
        ride_section(r)?,
        road_section(r)?,
        pareto_section(r)?,
        super::passive::section(r)?,
        nonlinear_section(r),
    ];
    sections.extend(super::physical::section(r)?);
    sections.push(conclusions_section(r));
    sections.push(assumptions_section(r));
    sections.push(files_section());
    Ok(Document {
        title: "HIIRS: reproduction of Guo et al., Electronics 2023, 12, 891".into(),
        intro: vec![
            format!(
                "Generated by `hiirs reproduce` ({} budget, seed {}). Every table shows our value, the paper's value and the relative difference (ours − paper)/|paper|; differences above 10 % are marked ⚠. Every figure's caption states what the paper's figure shows and whether ours agrees; the statements are computed from this run's results.",
                if r.quick { "quick" } else { "full" },
                r.seed
            ),
            "The model is pinned by MODEL.md: where it departs from the paper, it wins (see Model assumptions). MODEL.md §7 expects the HIIRS absolute J1 values, the Morris ranking and the HIIRS-vs-TS margins to differ from the paper's; those differences are findings, not tuning targets.".into(),
        ],
        sections,
    })
}

fn initial_section(r: &Results) -> Section {
    let [p_r, p_dc, p_qm] = paper::INITIAL_HIIRS_PARAMS;
    let mut t = Table::new(
        "initial-designs",
        format!(
            "Initial designs (Table 5 and Table 6 \"Initial\" columns): TS and ARB at c_e = {} N·s/m, k_a = {:e} N·m/rad; HIIRS at R = {p_r} Ω, D_c = {p_dc} m, q_m = {p_qm:e} m³/rev",
            paper::INITIAL_DAMPING,
            paper::INITIAL_ARB_STIFFNESS,
        ),
        &["suspension", "quantity", "ours", "paper", "difference"],
    );
    for d in &r.initial {
        let (ride, j2) = match d.kind {
            SuspensionKind::Ts => (paper::T5_TS, paper::T6_TS_J2),
            SuspensionKind::Arb => (paper::T5_ARB, paper::T6_ARB_J2),
            SuspensionKind::Hiirs => (paper::T5_HIIRS, paper::T6_HIIRS_J2),
        };
        let k = d.kind.label();
        let i = &d.indices;
        t.compare(
            &[k, "bounce acceleration RMS, m/s²"],
            i.bounce_acceleration,
            Some(ride.bounce[0]),
        );
        t.compare(
            &[k, "roll acceleration RMS, rad/s²"],
            i.roll_acceleration,
            Some(ride.roll[0]),
        );
        t.compare(
            &[k, "J1 total weighted acceleration RMS, m/s²"],
            i.ride_comfort,
            Some(ride.j1[0]),
        );
        t.compare(
            &[k, "J2 tire dynamic load RMS, N"],
            i.road_holding,
            Some(j2[0]),
        );
        if d.kind == SuspensionKind::Hiirs {
            t.compare(&[k, "J3 harvested power, W"], i.harvested_power, None);
            t.compare(
                &[k, "J3 with separate motors, W"],
                i.harvested_power_separate,
                None,
            );
        }
    }
    Section {
        id: "initial".into(),
        title: "Initial designs".into(),
        blocks: vec![
            para("The three suspensions at the config's values. MODEL.md §7: Table 5's \"Initial\" column is inconsistent with its optimised columns (TS at 3800 N·s/m gives J1 ≈ 1.06, the paper prints 1.6866), so large differences in the J1 rows are expected."),
            Block::Table(t),
        ],
    }
}

fn paper_rank(o: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..paper::TABLE4.len()).collect();
    order.sort_by(|&a, &b| paper::TABLE4[b].2[o].total_cmp(&paper::TABLE4[a].2[o]));
    let mut rank = vec![0; order.len()];
    for (pos, i) in order.into_iter().enumerate() {
        rank[i] = pos + 1;
    }
    rank
}

fn sensitivity_section(r: &Results) -> Result<Section, StudyError> {
    let s = &r.sensitivity.settings;
    let mut t = Table::new(
        "table-4",
        "Table 4: Morris sensitivity (share μ*/Σμ*) of the nine Table 3 parameters",
        &[
            "objective",
            "parameter",
            "ours",
            "paper",
            "difference",
            "our rank",
            "paper rank",
        ],
    );
    let mut blocks = vec![para(format!(
        "Morris screening of the nine Table 3 parameters on their Table 3 ranges (uniform): r = {} trajectories, p = {} levels, {} evaluations, seed {}. The paper's \"sensitivity\" is the share μ*/Σμ*.",
        s.trajectories,
        s.levels,
        s.evaluations(),
        s.seed
    ))];
    let mut figures = Vec::new();
    for (o, objective) in r.sensitivity.objectives.iter().enumerate() {
        let rows = r.sensitivity.morris_rows(o).unwrap_or_default();
        let paper_row = objective.paper_row().unwrap_or(o);
        let prank = paper_rank(paper_row);
        for (p, (key, symbol, shares)) in paper::TABLE4.iter().enumerate() {
            let Some(row) = rows.iter().find(|row| row.key == *key) else {
                continue;
            };
            let mut cells = vec![Cell::new(objective.symbol()), Cell::new(*symbol)];
            cells.extend(crate::doc::comparison_cells(
                row.share,
                Some(shares[paper_row]),
            ));
            cells.push(Cell::new(row.rank.to_string()));
            cells.push(Cell::new(prank[p].to_string()));
            t.rows.push(cells);
        }
        let mut sorted = rows.clone();
        sorted.sort_by_key(|row| row.rank);
        let paper_of = |key: &str| {
            paper::TABLE4
                .iter()
                .find(|(k, ..)| *k == key)
                .map(|(.., shares)| shares[paper_row])
                .unwrap_or(f64::NAN)
        };
        let our_shares: Vec<f64> = sorted.iter().map(|row| row.share).collect();
        let paper_shares: Vec<f64> = sorted.iter().map(|row| paper_of(&row.key)).collect();
        let svg = BarChart::new(
            &format!(
                "Morris shares of {} {} (r = {}, seed {})",
                objective.symbol(),
                objective.label(),
                s.trajectories,
                s.seed
            ),
            &sorted
                .iter()
                .map(|row| short_name(&row.key))
                .collect::<Vec<_>>(),
            "sensitivity μ*/Σμ*",
        )
        .bars("share (ours)", &our_shares)
        .bars("share (paper)", &paper_shares)
        .line(
            "cumulative (ours)",
            &cumulative_shares(&our_shares),
            "cumulative share",
        )
        .line(
            "cumulative (paper)",
            &cumulative_shares(&paper_shares),
            "cumulative share",
        )
        .legend(SeriesLabelPosition::MiddleRight)
        .to_svg()?;
        let (top, cumulative) = claims::top3(r, o);
        let paper_top: &[&str] = if paper_row == 2 {
            &paper::TOP3_J3
        } else {
            &paper::TOP3_J1_J2
        };
        let same_set = paper_top.iter().all(|p| top.iter().any(|t| t == p));
        let same_order = top.iter().zip(paper_top).all(|(a, b)| a == b);
        let letter = ['a', 'b', 'c'][o.min(2)];
        figures.push(figure(
            &format!("fig-4{letter}"),
            format!(
                "Fig. 4{letter} ({}). The paper's Fig. 4 shows each parameter's share with the cumulative share (here ours and the paper's side by side, in our rank order): for {} the top three are {} with more than {:.0} % cumulative. Ours: the top three are {} with {:.1} % cumulative — the set {}, the order {}, the cumulative share {} 90 %.",
                objective.symbol(),
                objective.symbol(),
                paper_top.join(", "),
                100.0 * paper::TOP3_CUMULATIVE,
                top.join(", "),
                100.0 * cumulative,
                if same_set { "agrees" } else { "does not agree" },
                if same_order { "agrees" } else { "does not agree" },
                if cumulative > paper::TOP3_CUMULATIVE { "exceeds" } else { "does not exceed" },
            ),
            svg,
        ));
    }
    blocks.push(Block::Table(t));
    blocks.extend(figures);
    Ok(Section {
        id: "sensitivity".into(),
        title: "Sensitivity: Morris screening (Table 4, Fig. 4)".into(),
        blocks,
    })
}

fn range_text(lo: f64, hi: f64) -> String {
    format!("[{}, {}]", paper_num(lo), paper_num(hi))
}

/// Rows of the optimised parameters (Tables 5 and 6).
fn parameter_rows(
    t: &mut Table,
    o: &hiirs_study::reproduce::Optima,
    hiirs: [f64; 3],
    ts: f64,
    arb: [f64; 2],
    initial: &Design,
) {
    let names = [
        "HIIRS resistance R, Ω",
        "HIIRS cylinder bore D_c, m",
        "HIIRS motor displacement q_m, m³/rev",
    ];
    for (k, key) in paper::HIIRS_KEYS.iter().enumerate() {
        let (lo, hi) = paper::HIIRS_RANGES[k];
        t.compare(
            &[names[k], &range_text(lo, hi), &num(initial.value(key))],
            o.hiirs.value(key),
            Some(hiirs[k]),
        );
    }
    let (dlo, dhi) = paper::DAMPING_RANGE;
    let (klo, khi) = paper::ARB_STIFFNESS_RANGE;
    t.compare(
        &[
            "TS damping c_e, N·s/m",
            &range_text(dlo, dhi),
            &num(initial.value(TS_KEY)),
        ],
        o.ts.value(TS_KEY),
        Some(ts),
    );
    t.compare(
        &[
            "ARB stiffness k_a, N·m/rad",
            &range_text(klo, khi),
            &num(initial.value(ARB_KEYS[0])),
        ],
        o.arb.value(ARB_KEYS[0]),
        Some(arb[0]),
    );
    t.compare(
        &[
            "ARB damping c_e, N·s/m",
            &range_text(dlo, dhi),
            &num(initial.value(ARB_KEYS[1])),
        ],
        o.arb.value(ARB_KEYS[1]),
        Some(arb[1]),
    );
}

fn initial_of(r: &Results, kind: SuspensionKind) -> &Design {
    r.initial
        .iter()
        .find(|d| d.kind == kind)
        .expect("initial design")
}

fn ride_section(r: &Results) -> Result<Section, StudyError> {
    let o = &r.ride;
    let mut t = Table::new(
        "table-5",
        "Table 5: ride comfort (J1) optimisation",
        &[
            "quantity",
            "range",
            "initial (ours)",
            "optimised (ours)",
            "optimised (paper)",
            "difference",
        ],
    );
    parameter_rows(
        &mut t,
        o,
        paper::T5_HIIRS_PARAMS,
        paper::T5_TS_DAMPING,
        paper::T5_ARB_PARAMS,
        initial_of(r, SuspensionKind::Hiirs),
    );
    for (d, p) in [
        (&o.hiirs, paper::T5_HIIRS),
        (&o.ts, paper::T5_TS),
        (&o.arb, paper::T5_ARB),
    ] {
        let k = d.kind.label();
        let init = &initial_of(r, d.kind).indices;
        t.compare(
            &[
                &format!("Bounce acceleration RMS of {k}"),
                "",
                &num(init.bounce_acceleration),
            ],
            d.indices.bounce_acceleration,
            Some(p.bounce[1]),
        );
        t.compare(
            &[
                &format!("Roll acceleration RMS of {k}"),
                "",
                &num(init.roll_acceleration),
            ],
            d.indices.roll_acceleration,
            Some(p.roll[1]),
        );
        t.compare(
            &[
                &format!("Total weighted acceleration RMS of {k}"),
                "",
                &num(init.ride_comfort),
            ],
            d.indices.ride_comfort,
            Some(p.j1[1]),
        );
    }

    // Fig. 5a: J1 initial and optimised.
    let kinds = [
        SuspensionKind::Ts,
        SuspensionKind::Arb,
        SuspensionKind::Hiirs,
    ];
    let opt = |k: SuspensionKind| match k {
        SuspensionKind::Ts => &o.ts,
        SuspensionKind::Arb => &o.arb,
        SuspensionKind::Hiirs => &o.hiirs,
    };
    let paper_row = |k: SuspensionKind| match k {
        SuspensionKind::Ts => paper::T5_TS,
        SuspensionKind::Arb => paper::T5_ARB,
        SuspensionKind::Hiirs => paper::T5_HIIRS,
    };
    let fig5a = grouped_bars(
        "J1 before and after ride-comfort optimisation",
        &kinds
            .iter()
            .map(|k| k.label().to_string())
            .collect::<Vec<_>>(),
        &[
            (
                "initial (ours)".into(),
                kinds
                    .iter()
                    .map(|&k| initial_of(r, k).indices.ride_comfort)
                    .collect(),
            ),
            (
                "optimised (ours)".into(),
                kinds.iter().map(|&k| opt(k).indices.ride_comfort).collect(),
            ),
            (
                "initial (paper)".into(),
                kinds.iter().map(|&k| paper_row(k).j1[0]).collect(),
            ),
            (
                "optimised (paper)".into(),
                kinds.iter().map(|&k| paper_row(k).j1[1]).collect(),
            ),
        ],
        "J1, m/s²",
    )?;
    let all_fall = kinds
        .iter()
        .all(|&k| opt(k).indices.ride_comfort < initial_of(r, k).indices.ride_comfort);
    let best = kinds
        .iter()
        .min_by(|a, b| {
            opt(**a)
                .indices
                .ride_comfort
                .total_cmp(&opt(**b).indices.ride_comfort)
        })
        .expect("three");
    let (p_hiirs, p_ts, p_arb) = (
        paper::T5_HIIRS.j1[1],
        paper::T5_TS.j1[1],
        paper::T5_ARB.j1[1],
    );
    let fig5a_caption = format!(
        "Fig. 5a. The paper's Fig. 5a compares the performances before and after optimisation: J1 falls for all three suspensions and the optimised HIIRS is lowest ({p_hiirs} against {p_ts} for TS and {p_arb} for ARB). Ours: J1 falls from {} to {} (TS), {} to {} (ARB), {} to {} (HIIRS); it {} for all three; the lowest optimised J1 is the {} — {} with the paper.",
        num(initial_of(r, SuspensionKind::Ts).indices.ride_comfort), num(o.ts.indices.ride_comfort),
        num(initial_of(r, SuspensionKind::Arb).indices.ride_comfort), num(o.arb.indices.ride_comfort),
        num(initial_of(r, SuspensionKind::Hiirs).indices.ride_comfort), num(o.hiirs.indices.ride_comfort),
        if all_fall { "falls" } else { "does not fall" },
        best.label(),
        yes(all_fall && *best == SuspensionKind::Hiirs),
    );

    // Fig. 5b: parameters relative to initial.
    let init_h = initial_of(r, SuspensionKind::Hiirs);
    let ratios_ours = [
        o.hiirs.value(paper::HIIRS_KEYS[0]) / init_h.value(paper::HIIRS_KEYS[0]),
        o.hiirs.value(paper::HIIRS_KEYS[1]) / init_h.value(paper::HIIRS_KEYS[1]),
        o.hiirs.value(paper::HIIRS_KEYS[2]) / init_h.value(paper::HIIRS_KEYS[2]),
        o.ts.value(TS_KEY) / init_h.value(TS_KEY),
        o.arb.value(ARB_KEYS[0]) / init_h.value(ARB_KEYS[0]),
        o.arb.value(ARB_KEYS[1]) / init_h.value(ARB_KEYS[1]),
    ];
    let ratios_paper = [
        paper::T5_HIIRS_PARAMS[0] / paper::INITIAL_HIIRS_PARAMS[0],
        paper::T5_HIIRS_PARAMS[1] / paper::INITIAL_HIIRS_PARAMS[1],
        paper::T5_HIIRS_PARAMS[2] / paper::INITIAL_HIIRS_PARAMS[2],
        paper::T5_TS_DAMPING / paper::INITIAL_DAMPING,
        paper::T5_ARB_PARAMS[0] / paper::INITIAL_ARB_STIFFNESS,
        paper::T5_ARB_PARAMS[1] / paper::INITIAL_DAMPING,
    ];
    let names = ["R", "D_c", "q_m", "c_e TS", "k_a ARB", "c_e ARB"];
    let fig5b = grouped_bars(
        "Optimised parameters relative to their initial values",
        &names.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
        &[
            ("ours".into(), ratios_ours.to_vec()),
            ("paper".into(), ratios_paper.to_vec()),
        ],
        "optimised / initial",
    )?;
    let direction = |x: f64| {
        if x > 1.0 {
            "up"
        } else if x < 1.0 {
            "down"
        } else {
            "unchanged"
        }
    };
    let same: Vec<&str> = names
        .iter()
        .zip(ratios_ours.iter().zip(&ratios_paper))
        .filter(|(_, (a, b))| direction(**a) == direction(**b))
        .map(|(n, _)| *n)
        .collect();
    let fig5b_caption = format!(
        "Fig. 5b. The paper's Fig. 5b compares the parameters: the TS and ARB damping falls, and for the HIIRS R and q_m rise while D_c falls (a softer HIIRS). Ours (optimised/initial): {}. The direction of change agrees for {} of 6 parameters ({}).",
        names.iter().zip(&ratios_ours).map(|(n, v)| format!("{n} ×{}", num(*v))).collect::<Vec<_>>().join(", "),
        same.len(),
        if same.is_empty() { "none".to_string() } else { same.join(", ") },
    );

    // Fig. 6.
    let s = &r.spectra.ride;
    let fig6a = overlay(
        "Body bounce acceleration PSD, ride-comfort optima",
        "PSD, (m/s²)²/Hz",
        s,
        |x| &x.bounce_acceleration,
        true,
    )?;
    let fig6b = overlay(
        "Body roll acceleration PSD, ride-comfort optima",
        "PSD, (rad/s²)²/Hz",
        s,
        |x| &x.roll_acceleration,
        true,
    )?;
    let first_bounce: Vec<(String, Option<(f64, f64)>)> = s
        .iter()
        .map(|(n, x)| {
            (
                n.clone(),
                peaks(&x.frequency, &x.bounce_acceleration, 0.5, 20.0)
                    .first()
                    .copied(),
            )
        })
        .collect();
    let rms = [
        ("optimised TS", o.ts.indices.bounce_acceleration),
        ("optimised ARB", o.arb.indices.bounce_acceleration),
        ("optimised HIIRS", o.hiirs.indices.bounce_acceleration),
    ];
    let lowest = rms
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(n, _)| n.to_string())
        .unwrap_or_default();
    let fig6a_caption = format!(
        "Fig. 6a. The paper's Fig. 6a overlays the bounce acceleration PSDs of the three ride-comfort optima; its Table 5 gives the optimised HIIRS the lowest bounce RMS (0.7338 against 0.9567 for TS and 0.9541 for ARB). Ours: first bounce peaks {}; weighted bounce RMS {}; the lowest is the {} — {} with the paper.",
        first_bounce
            .iter()
            .map(|(n, p)| match p {
                Some((f, v)) => format!("{n} {} at {}", num(*v), hz(*f)),
                None => format!("{n} none"),
            })
            .collect::<Vec<_>>()
            .join("; "),
        rms.iter().map(|(n, v)| format!("{n} {}", num(*v))).collect::<Vec<_>>().join(", "),
        lowest,
        yes(lowest == "optimised HIIRS"),
    );
    let arb = find(s, "optimised ARB");
    let minimal = (0..arb.frequency.len())
        .filter(|&k| {
            s.iter()
                .all(|(_, x)| arb.roll_acceleration[k] <= x.roll_acceleration[k] * (1.0 + 1e-12))
        })
        .count() as f64
        / arb.frequency.len().max(1) as f64;
    let fig6b_caption = format!(
        "Fig. 6b. The paper's Fig. 6b shows the roll acceleration PSD of the optimised ARB minimal at every frequency. Ours: the optimised ARB's roll PSD is the lowest of the three at {:.0} % of the frequencies from {} to {} — {} with the paper.",
        100.0 * minimal,
        hz(arb.frequency[0]),
        hz(*arb.frequency.last().expect("grid")),
        yes(minimal > 0.95),
    );

    // Roll optimisation (§5.1.1).
    let [h, a] = &r.roll;
    let mut roll = Table::new(
        "roll-optimum",
        "Section 5.1.1: roll acceleration RMS of the HIIRS and the ARB optimised for roll acceleration",
        &["quantity", "ours", "paper", "difference"],
    );
    roll.compare(
        &["HIIRS roll acceleration RMS, rad/s²"],
        h.indices.roll_acceleration,
        Some(paper::ROLL_OPTIMUM[0]),
    );
    roll.compare(
        &["ARB roll acceleration RMS, rad/s²"],
        a.indices.roll_acceleration,
        Some(paper::ROLL_OPTIMUM[1]),
    );
    roll.compare(
        &["HIIRS advantage over ARB, %"],
        improvement(h.indices.roll_acceleration, a.indices.roll_acceleration),
        Some(paper::ROLL_ADVANTAGE),
    );
    let roll_text = format!(
        "Roll optima: HIIRS at R = {} Ω, D_c = {} m, q_m = {} m³/rev; ARB at k_a = {} N·m/rad, c_e = {} N·s/m (both within the Table 5 ranges).",
        num(h.value(paper::HIIRS_KEYS[0])), num(h.value(paper::HIIRS_KEYS[1])), num(h.value(paper::HIIRS_KEYS[2])),
        num(a.value(ARB_KEYS[0])), num(a.value(ARB_KEYS[1])),
    );

    Ok(Section {
        id: "ride".into(),
        title: "Ride comfort optimisation (Table 5, Figs. 5–6, §5.1.1)".into(),
        blocks: vec![
            para(format!(
                "Each suspension's J1 minimised over its Table 5 variables (TS: c_e; ARB: k_a, c_e; HIIRS: R, D_c, q_m) by the genetic algorithm of `hiirs optimize` (population {}, {} generations, seed {}; R searched in log space), its best design then polished by a compass search down to a unit step of {}.",
                r.budget.population, r.budget.generations, r.seed, num(r.budget.tolerance)
            )),
            Block::Table(t),
            figure("fig-5a", fig5a_caption, fig5a),
            figure("fig-5b", fig5b_caption, fig5b),
            figure("fig-6a", fig6a_caption, fig6a),
            figure("fig-6b", fig6b_caption, fig6b),
            Block::Table(roll),
            para(roll_text),
        ],
    })
}

fn road_section(r: &Results) -> Result<Section, StudyError> {
    let o = &r.road;
    let mut t = Table::new(
        "table-6",
        "Table 6: road holding (J2) optimisation",
        &[
            "quantity",
            "range",
            "initial (ours)",
            "optimised (ours)",
            "optimised (paper)",
            "difference",
        ],
    );
    parameter_rows(
        &mut t,
        o,
        paper::T6_HIIRS_PARAMS,
        paper::T6_TS_DAMPING,
        paper::T6_ARB_PARAMS,
        initial_of(r, SuspensionKind::Hiirs),
    );
    for (d, p) in [
        (&o.hiirs, paper::T6_HIIRS_J2),
        (&o.ts, paper::T6_TS_J2),
        (&o.arb, paper::T6_ARB_J2),
    ] {
        let init = &initial_of(r, d.kind).indices;
        t.compare(
            &[
                &format!("Tire dynamic load RMS of {}", d.kind.label()),
                "",
                &num(init.road_holding),
            ],
            d.indices.road_holding,
            Some(p[1]),
        );
    }
    let mut t7 = Table::new(
        "table-7",
        "Table 7: the two optimised HIIRS",
        &[
            "optimisation objective",
            "quantity",
            "ours",
            "paper",
            "difference",
        ],
    );
    for (k, (d, params, label)) in [
        (&r.ride.hiirs, paper::T5_HIIRS_PARAMS, "ride comfort"),
        (&r.road.hiirs, paper::T6_HIIRS_PARAMS, "road holding"),
    ]
    .into_iter()
    .enumerate()
    {
        for (p, key) in paper::HIIRS_KEYS.iter().enumerate() {
            t7.compare(&[label, &short_name(key)], d.value(key), Some(params[p]));
        }
        t7.compare(
            &[label, "ride comfort J1"],
            d.indices.ride_comfort,
            Some(paper::T7_J1[k]),
        );
        t7.compare(
            &[label, "road holding J2"],
            d.indices.road_holding,
            Some(paper::T7_J2[k]),
        );
    }

    // Claims of §5.1.
    let mut claims = Table::new(
        "claims-single",
        "Claims of §5.1: improvements of the optimised suspensions, %",
        &["claim", "ours", "paper", "difference"],
    );
    let (ride, road) = (&r.ride, &r.road);
    claims.compare(
        &["ride comfort: optimised HIIRS vs optimised TS"],
        improvement(
            ride.hiirs.indices.ride_comfort,
            ride.ts.indices.ride_comfort,
        ),
        Some(paper::RIDE_IMPROVEMENT[0]),
    );
    claims.compare(
        &["ride comfort: optimised HIIRS vs optimised ARB"],
        improvement(
            ride.hiirs.indices.ride_comfort,
            ride.arb.indices.ride_comfort,
        ),
        Some(paper::RIDE_IMPROVEMENT[1]),
    );
    claims.compare(
        &["road holding: optimised HIIRS vs optimised TS"],
        improvement(
            road.hiirs.indices.road_holding,
            road.ts.indices.road_holding,
        ),
        Some(paper::ROAD_IMPROVEMENT[0]),
    );
    claims.compare(
        &["road holding: optimised HIIRS vs optimised ARB"],
        improvement(
            road.hiirs.indices.road_holding,
            road.arb.indices.road_holding,
        ),
        Some(paper::ROAD_IMPROVEMENT[1]),
    );
    let its = &initial_of(r, SuspensionKind::Ts).indices;
    let iarb = &initial_of(r, SuspensionKind::Arb).indices;
    claims.compare(
        &["J2 decrease of TS, initial to optimised"],
        improvement(road.ts.indices.road_holding, its.road_holding),
        Some(paper::T6_J2_DECREASE[0]),
    );
    claims.compare(
        &["J2 decrease of ARB, initial to optimised"],
        improvement(road.arb.indices.road_holding, iarb.road_holding),
        Some(paper::T6_J2_DECREASE[1]),
    );

    // Fig. 7 and 8.
    let s = &r.spectra.road;
    let fig7 = overlay(
        "Left tire dynamic load PSD, road-holding optima",
        "PSD, N²/Hz",
        s,
        |x| &x.tire_load_left,
        false,
    )?;
    let fig8 = overlay(
        "|H| left wheel displacement / right road input, road-holding optima",
        "|H|, m/m",
        s,
        |x| &x.magnitude[0][1],
        true,
    )?;
    let tire: Vec<(String, Vec<(f64, f64)>)> = s
        .iter()
        .map(|(n, x)| (n.clone(), peaks(&x.frequency, &x.tire_load_left, 0.5, 25.0)))
        .collect();
    let hiirs_peaks = &tire
        .iter()
        .find(|(n, _)| n == "optimised HIIRS")
        .expect("hiirs")
        .1;
    let others_max = tire
        .iter()
        .filter(|(n, _)| n != "optimised HIIRS")
        .map(|(_, p)| p.len())
        .max()
        .unwrap_or(0);
    let near = |p: &[(f64, f64)]| {
        p.iter()
            .find(|(f, _)| (3.0..=4.2).contains(f))
            .map(|(f, _)| *f)
    };
    let extra = near(hiirs_peaks);
    let fig7_caption = format!(
        "Fig. 7. The paper's Fig. 7 shows the tire dynamic load PSDs of the road-holding optima: the HIIRS curve has {} peaks, one more than TS and ARB, the additional one at {} Hz. Ours: peaks {}. The HIIRS has {} peaks against at most {} for TS and ARB{} — {} with the paper.",
        paper::HIIRS_TIRE_PEAKS,
        paper::EXTRA_TIRE_PEAK_HZ,
        tire.iter().map(|(n, p)| format!("{n} at {}", peak_list(p))).collect::<Vec<_>>().join("; "),
        hiirs_peaks.len(),
        others_max,
        match extra {
            Some(f) => format!(", with a peak at {} (paper {} Hz)", hz(f), paper::EXTRA_TIRE_PEAK_HZ),
            None => ", with no peak between 3.0 and 4.2 Hz".into(),
        },
        yes(hiirs_peaks.len() > others_max && extra.is_some()),
    );
    let cross: Vec<(String, Vec<(f64, f64)>)> = s
        .iter()
        .map(|(n, x)| {
            (
                n.clone(),
                peaks(&x.frequency, &x.magnitude[0][1], 0.5, 25.0),
            )
        })
        .collect();
    let hc = &cross
        .iter()
        .find(|(n, _)| n == "optimised HIIRS")
        .expect("hiirs")
        .1;
    let ts_near = cross
        .iter()
        .filter(|(n, _)| n != "optimised HIIRS")
        .any(|(_, p)| near(p).is_some());
    let fig8_caption = format!(
        "Fig. 8. The paper's Fig. 8 shows the amplitude of the left wheel displacement per right road input: the HIIRS curve has an additional peak near 3.6 Hz (the interconnection). Ours: peaks {}. {} — {} with the paper.",
        cross.iter().map(|(n, p)| format!("{n} at {}", peak_list(p))).collect::<Vec<_>>().join("; "),
        match near(hc) {
            Some(f) => format!("The HIIRS has a peak at {}{}", hz(f), if ts_near { ", but so does TS or ARB" } else { " that TS and ARB lack" }),
            None => "The HIIRS has no peak between 3.0 and 4.2 Hz".into(),
        },
        yes(near(hc).is_some() && !ts_near),
    );

    Ok(Section {
        id: "road".into(),
        title: "Road holding optimisation (Tables 6–7, Figs. 7–8)".into(),
        blocks: vec![
            para(format!(
                "Each suspension's J2 minimised over its Table 6 variables, as for J1. The paper's ARB optimum k_a = {:e} lies outside its own range; ours is kept within [{:e}, {:e}], so a large difference in that row is expected.",
                paper::T6_ARB_PARAMS[0],
                paper::ARB_STIFFNESS_RANGE.0,
                paper::ARB_STIFFNESS_RANGE.1,
            )),
            Block::Table(t),
            Block::Table(t7),
            Block::Table(claims),
            figure("fig-7", fig7_caption, fig7),
            figure("fig-8", fig8_caption, fig8),
        ],
    })
}

/// Spearman's ρ between two of J1, J2, J3 (0, 1, 2) on the front, as reported, and whether
/// they conflict (the convention of [`Correlation`]).
pub fn conflict(front: &[Indices], a: usize, b: usize) -> (Option<f64>, Option<bool>) {
    let c = Correlation::along(front, Index::PAPER[a], Index::PAPER[b]);
    (c.spearman, c.conflict)
}

fn pareto_section(r: &Results) -> Result<Section, StudyError> {
    let f = &r.front;
    let mut t = Table::new(
        "table-8",
        "Table 8: the front's best ride comfort (X1), best road holding (X2) and most power (X3)",
        &["point", "quantity", "ours", "paper", "difference"],
    );
    for k in 0..3 {
        let (p, i) = f.pick(k);
        let pp = paper::TABLE8[k];
        let name = format!("X{}", k + 1);
        t.compare(&[&name, "Resistance R, Ω"], p[0], Some(pp.params[0]));
        t.compare(
            &[&name, "Inner diameter of hydraulic cylinder D_c, m"],
            p[1],
            Some(pp.params[1]),
        );
        t.compare(
            &[&name, "Displacement of hydraulic motor q_m, m³/rev"],
            p[2],
            Some(pp.params[2]),
        );
        t.compare(
            &[&name, "Bounce acceleration RMS, m/s²"],
            i.bounce_acceleration,
            Some(pp.bounce),
        );
        t.compare(
            &[&name, "Roll acceleration RMS, rad/s²"],
            i.roll_acceleration,
            Some(pp.roll),
        );
        t.compare(
            &[&name, "Total acceleration RMS J1, m/s²"],
            i.ride_comfort,
            Some(pp.j1),
        );
        t.compare(
            &[&name, "Tire dynamic load RMS J2, N"],
            i.road_holding,
            Some(pp.j2),
        );
        t.compare(
            &[&name, "Energy-harvesting power J3, W"],
            i.harvested_power,
            Some(pp.j3),
        );
    }
    let (_, x3) = f.pick(2);
    let mut claims = Table::new(
        "claims-front",
        "Claims of §5.2 about the front",
        &["claim", "ours", "paper", "difference"],
    );
    claims.compare(
        &["maximum harvested power on the front, W"],
        x3.harvested_power,
        Some(paper::MAX_POWER),
    );
    claims.compare(
        &["ride comfort of X3 vs the J1-optimised TS, % better"],
        improvement(x3.ride_comfort, r.ride.ts.indices.ride_comfort),
        Some(paper::PARETO_IMPROVEMENT[0]),
    );
    claims.compare(
        &["road holding of X3 vs the J2-optimised TS, % better"],
        improvement(x3.road_holding, r.road.ts.indices.road_holding),
        Some(paper::PARETO_IMPROVEMENT[1]),
    );

    let mut conflicts = Table::new(
        "conflicts",
        "Trade-offs on the front (Fig. 10): Spearman's rank correlation between the objectives over the non-dominated designs",
        &["pair", "Spearman ρ", "ours", "paper", "agrees"],
    );
    let symbols = ["J1", "J2", "J3"];
    let mut verdicts = Vec::new();
    for (a, b, paper_conflict) in paper::CONFLICTS {
        let ia = symbols.iter().position(|s| *s == a).expect("symbol");
        let ib = symbols.iter().position(|s| *s == b).expect("symbol");
        let (rho, ours) = conflict(&f.indices, ia, ib);
        let text = |c: bool| if c { "conflict" } else { "no conflict" };
        let agrees = ours == Some(paper_conflict);
        verdicts.push((a, b, rho, ours, paper_conflict));
        conflicts.rows.push(vec![
            Cell::new(format!("{a}–{b}")),
            Cell::new(
                rho.map(|v| format!("{v:+.3}"))
                    .unwrap_or_else(|| "n/a".into()),
            ),
            Cell::new(ours.map(text).unwrap_or("n/a")),
            Cell::new(text(paper_conflict)),
            if agrees {
                Cell::new("yes")
            } else {
                Cell::flagged("no ⚠")
            },
        ]);
    }

    // Fig. 9 and 10.
    let points: Vec<[f64; 3]> = f
        .indices
        .iter()
        .map(|i| [i.ride_comfort, i.road_holding, i.harvested_power])
        .collect();
    let highlighted: Vec<(String, [f64; 3])> = (0..3)
        .map(|k| (format!("X{}", k + 1), points[f.picks[k]]))
        .collect();
    let fig9 = scatter3d(
        "Pareto front in the objective space",
        ["J1, m/s²", "J2, N", "J3, W"],
        &points,
        &highlighted,
    )?;
    let span = |k: usize| {
        (
            points.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min),
            points
                .iter()
                .map(|p| p[k])
                .fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let paper_span = |pick: fn(&paper::ParetoPoint) -> f64| {
        (
            paper::TABLE8.iter().map(pick).fold(f64::INFINITY, f64::min),
            paper::TABLE8
                .iter()
                .map(pick)
                .fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let spans = [span(0), span(1), span(2)];
    let paper_spans = [
        paper_span(|p| p.j1),
        paper_span(|p| p.j2),
        paper_span(|p| p.j3),
    ];
    let overlaps: Vec<bool> = spans
        .iter()
        .zip(&paper_spans)
        .map(|(o, p)| o.0 <= p.1 && p.0 <= o.1)
        .collect();
    let [(p_j1_lo, p_j1_hi), (p_j2_lo, p_j2_hi), (p_j3_lo, p_j3_hi)] = paper_spans;
    let fig9_caption = format!(
        "Fig. 9. The paper's Fig. 9 shows the NSGA-II front in (J1, J2, J3) with X1, X2, X3 marked (X1–X3 span J1 {p_j1_lo}–{p_j1_hi}, J2 {p_j2_lo}–{p_j2_hi} N, J3 {p_j3_lo}–{p_j3_hi} W). Ours: {} front designs from {} evaluations; J1 {}–{} m/s², J2 {}–{} N, J3 {}–{} W; X1 = ({}, {}, {}), X2 = ({}, {}, {}), X3 = ({}, {}, {}). Our front's ranges overlap the paper's in J1: {}, J2: {}, J3: {} — {} with the paper.",
        points.len(),
        f.evaluated,
        num(spans[0].0),
        num(spans[0].1),
        num(spans[1].0),
        num(spans[1].1),
        num(spans[2].0),
        num(spans[2].1),
        num(highlighted[0].1[0]),
        num(highlighted[0].1[1]),
        num(highlighted[0].1[2]),
        num(highlighted[1].1[0]),
        num(highlighted[1].1[1]),
        num(highlighted[1].1[2]),
        num(highlighted[2].1[0]),
        num(highlighted[2].1[1]),
        num(highlighted[2].1[2]),
        if overlaps[0] { "yes" } else { "no" },
        if overlaps[1] { "yes" } else { "no" },
        if overlaps[2] { "yes" } else { "no" },
        yes(overlaps.iter().all(|&o| o)),
    );
    let mut blocks = vec![
        para(format!(
            "The three objectives (J1, J2 minimised, J3 maximised) over R, D_c, q_m on their Table 5 ranges, solved as in the paper by NSGA-II (`hiirs pareto`: population {}, {} generations, seed {}, R searched in log space): {} evaluations, {} distinct designs on the first front, normalised hypervolume {}. X1, X2, X3 are the front's best J1, best J2 and largest J3.",
            r.budget.nsga_population,
            f.generations,
            r.seed,
            f.evaluated,
            f.params.len(),
            num(f.hypervolume),
        )),
        Block::Table(t),
        Block::Table(claims),
        Block::Table(conflicts),
        figure("fig-9", fig9_caption, fig9),
    ];
    let labels = ["J1, m/s²", "J2, N", "J3, W"];
    for (letter, (a, b)) in ['a', 'b', 'c']
        .into_iter()
        .zip([(0usize, 1usize), (0, 2), (1, 2)])
    {
        let svg = scatter2d(
            &format!("Front projection: {} vs {}", symbols[b], symbols[a]),
            labels[a],
            labels[b],
            &points.iter().map(|p| (p[a], p[b])).collect::<Vec<_>>(),
            &highlighted
                .iter()
                .map(|(name, p)| (name.clone(), (p[a], p[b])))
                .collect::<Vec<_>>(),
        )?;
        let v = verdicts
            .iter()
            .find(|(x, y, ..)| *x == symbols[a] && *y == symbols[b])
            .expect("pair");
        let caption = format!(
            "Fig. 10{letter}. The paper's Fig. 10{letter} shows {}–{} {} on the front. Ours: Spearman ρ({}, {}) = {}, so {} — {} with the paper.",
            symbols[a], symbols[b],
            if v.4 { "in conflict" } else { "not (completely) in conflict" },
            symbols[a], symbols[b],
            v.2.map(|x| format!("{x:+.3}")).unwrap_or_else(|| "n/a".into()),
            match v.3 { Some(true) => "they conflict", Some(false) => "they do not conflict", None => "undetermined" },
            yes(v.3 == Some(v.4)),
        );
        blocks.push(figure(&format!("fig-10{letter}"), caption, svg));
    }

    // Fig. 11.
    let s = &r.spectra.front;
    let fig11a = overlay(
        "Bounce acceleration PSD: optimised TS and X1–X3",
        "PSD, (m/s²)²/Hz",
        s,
        |x| &x.bounce_acceleration,
        true,
    )?;
    let fig11b = overlay(
        "Roll acceleration PSD: optimised TS and X1–X3",
        "PSD, (rad/s²)²/Hz",
        s,
        |x| &x.roll_acceleration,
        true,
    )?;
    let fig11c = overlay(
        "Left tire dynamic load PSD: optimised TS and X1–X3",
        "PSD, N²/Hz",
        s,
        |x| &x.tire_load_left,
        false,
    )?;
    let first =
        |x: &ResponseSpectra, y: &Vec<f64>| peaks(&x.frequency, y, 0.5, 25.0).first().copied();
    let bounce_first: Vec<(String, f64)> = s
        .iter()
        .map(|(n, x)| {
            (
                n.clone(),
                first(x, &x.bounce_acceleration)
                    .map(|p| p.1)
                    .unwrap_or(f64::NAN),
            )
        })
        .collect();
    let mut order = bounce_first.clone();
    order.sort_by(|a, b| b.1.total_cmp(&a.1));
    let ts_largest = order
        .first()
        .map(|o| o.0 == "optimised TS")
        .unwrap_or(false);
    let x1_next = order.get(1).map(|o| o.0 == "X1").unwrap_or(false);
    let fig11a_caption = format!(
        "Fig. 11a. The paper's Fig. 11a: the first bounce peak is largest for the optimised TS, then X1, and lowest for X2 and X3. Ours, first bounce peak from largest: {} — {} with the paper.",
        order.iter().map(|(n, v)| format!("{n} {}", num(*v))).collect::<Vec<_>>().join(" > "),
        yes(ts_largest && x1_next),
    );
    let roll_first: Vec<(String, Option<f64>)> = s
        .iter()
        .map(|(n, x)| (n.clone(), first(x, &x.roll_acceleration).map(|p| p.0)))
        .collect();
    let ts_roll = roll_first
        .iter()
        .find(|(n, _)| n == "optimised TS")
        .and_then(|(_, f)| *f);
    let x_roll: Vec<f64> = roll_first
        .iter()
        .filter(|(n, _)| n != "optimised TS")
        .filter_map(|(_, f)| *f)
        .collect();
    let higher = ts_roll
        .map(|t| !x_roll.is_empty() && x_roll.iter().all(|&f| f > t))
        .unwrap_or(false);
    let fig11b_caption = format!(
        "Fig. 11b. The paper's Fig. 11b: the first roll peak of the optimised HIIRS is near {} Hz, that of the TS near {} Hz (the accumulator adds roll stiffness). Ours: first roll peaks {}. The HIIRS's first roll peak {} above the TS's — {} with the paper.",
        paper::ROLL_PEAK_HZ[0],
        paper::ROLL_PEAK_HZ[1],
        roll_first.iter().map(|(n, f)| format!("{n} at {}", f.map(hz).unwrap_or_else(|| "none".into()))).collect::<Vec<_>>().join("; "),
        if higher { "lies" } else { "does not lie" },
        yes(higher),
    );
    let tire_peaks: Vec<(String, Vec<(f64, f64)>)> = s
        .iter()
        .map(|(n, x)| (n.clone(), peaks(&x.frequency, &x.tire_load_left, 0.5, 25.0)))
        .collect();
    let ts_count = tire_peaks
        .iter()
        .find(|(n, _)| n == "optimised TS")
        .map(|(_, p)| p.len())
        .unwrap_or(0);
    let extra_all = tire_peaks
        .iter()
        .filter(|(n, _)| n != "optimised TS")
        .all(|(_, p)| p.len() > ts_count && p.iter().any(|(f, _)| (3.0..=4.0).contains(f)));
    let fig11c_caption = format!(
        "Fig. 11c. The paper's Fig. 11c: compared with the TS, the optimised HIIRS tire load PSDs have additional peaks at 3.2–3.6 Hz. Ours: peaks {}. {} — {} with the paper.",
        tire_peaks.iter().map(|(n, p)| format!("{n} at {}", peak_list(p))).collect::<Vec<_>>().join("; "),
        if extra_all { "Every X has more peaks than the TS, one between 3.0 and 4.0 Hz" } else { "Not every X has an additional peak between 3.0 and 4.0 Hz" },
        yes(extra_all),
    );
    let powers: Vec<f64> = (0..3).map(|k| f.pick(k).1.harvested_power).collect();
    let fig11d = grouped_bars(
        "Harvested power J3 of X1, X2, X3",
        &["X1".to_string(), "X2".to_string(), "X3".to_string()],
        &[
            ("ours".into(), powers.clone()),
            ("paper".into(), paper::TABLE8.iter().map(|p| p.j3).collect()),
        ],
        "J3, W",
    )?;
    let increasing = powers[0] < powers[1] && powers[1] < powers[2];
    let [x1, x2, x3] = paper::TABLE8.map(|p| p.j3);
    let fig11d_caption = format!(
        "Fig. 11d. The paper's Fig. 11d: the harvested power rises from X1 ({x1} W) to X2 ({x2} W) to X3 ({x3} W). Ours: {} W, {} W, {} W — the order {} with the paper.",
        num(powers[0]), num(powers[1]), num(powers[2]),
        yes(increasing),
    );
    blocks.push(figure("fig-11a", fig11a_caption, fig11a));
    blocks.push(figure("fig-11b", fig11b_caption, fig11b));
    blocks.push(figure("fig-11c", fig11c_caption, fig11c));
    blocks.push(figure("fig-11d", fig11d_caption, fig11d));
    Ok(Section {
        id: "pareto".into(),
        title: "Three-objective front (Table 8, Figs. 9–11)".into(),
        blocks,
    })
}

fn nonlinear_section(r: &Results) -> Section {
    let blocks = match &r.nonlinear {
        None => vec![para(
            "Skipped by this budget: the linear model's shared-motor simplification (MODEL.md §5) is not checked in this run.",
        )],
        Some(Err(e)) => vec![para(format!(
            "The time-domain simulation failed, so the linear model is not checked in this run: {e}"
        ))],
        Some(Ok(c)) => {
            let mut t = Table::new(
                "linear-vs-nonlinear",
                "The linear frequency-domain indices against the nonlinear time-domain model (initial designs), mean over the seeds with 95 % Student-t intervals",
                &["suspension", "index", "linear", "nonlinear mean ± 95 % CI", "relative gap", "linear within CI"],
            );
            let names = ["J1 ride comfort, m/s²", "J2 road holding, N", "J3 harvested power, W", "bounce acceleration RMS, m/s²", "roll acceleration RMS, rad/s²"];
            let mut gaps = Vec::new();
            for k in [&c.ts, &c.hiirs] {
                let arr = |f: &hiirs_sim::Figures| [f.ride_comfort, f.road_holding, f.harvested_power, f.bounce_acceleration, f.roll_acceleration];
                let (lin, nl, ci, gap) = (arr(&k.linear), arr(&k.nonlinear), arr(&k.ci), arr(&k.relative_gap));
                for j in 0..5 {
                    if k.suspension != SuspensionKind::Hiirs && j == 2 {
                        continue;
                    }
                    gaps.push((k.suspension.label(), names[j], gap[j], k.linear_within_ci[j]));
                    t.rows.push(vec![
                        Cell::new(k.suspension.label()),
                        Cell::new(names[j]),
                        Cell::new(num(lin[j])),
                        Cell::new(format!("{} ± {}", num(nl[j]), num(ci[j]))),
                        if gap[j].abs() > crate::doc::LARGE_DIFFERENCE {
                            Cell::flagged(format!("{} ⚠", crate::format::percent(gap[j])))
                        } else {
                            Cell::new(crate::format::percent(gap[j]))
                        },
                        Cell::new(if k.linear_within_ci[j] { "yes" } else { "no" }),
                    ]);
                }
            }
            let large: Vec<String> = gaps
                .iter()
                .filter(|g| g.2.abs() > crate::doc::LARGE_DIFFERENCE)
                .map(|g| format!("{} {} ({})", g.0, g.1, crate::format::percent(g.2)))
                .collect();
            vec![
                para(format!(
                    "The initial TS and HIIRS simulated in the time domain (crates/hiirs-sim: check-valve rectifiers, gas accumulators, one shared motor–generator) on {} seeded road realisations of {} s each (seeds {}–{}), against the linear model's indices. The linear model gives each side its own motor impedance (MODEL.md §5); the nonlinear model is the judge of that simplification. Worst energy-balance residual: TS {}, HIIRS {}.",
                    c.seeds.len(),
                    num(c.duration),
                    c.seeds.first().copied().unwrap_or(0),
                    c.seeds.last().copied().unwrap_or(0),
                    crate::format::percent(c.ts.worst_energy_residual),
                    crate::format::percent(c.hiirs.worst_energy_residual),
                )),
                Block::Table(t),
                para(if large.is_empty() {
                    "Every index of the linear model lies within 10 % of the nonlinear model's mean.".to_string()
                } else {
                    format!("Indices whose linear value differs from the nonlinear mean by more than 10 %: {}.", large.join("; "))
                }),
            ]
        }
    };
    Section {
        id: "nonlinear".into(),
        title: "Linear versus nonlinear model".into(),
        blocks,
    }
}

/// The evidence of a claim as text, its numbers in the report's format.
pub fn evidence(parts: &[Part]) -> String {
    parts
        .iter()
        .map(|p| match p {
            Part::Text(t) => t.clone(),
            Part::Number(v) => num(*v),
            Part::Percent(v) => format!("{:.1} %", 100.0 * v),
            Part::Signed(v) => v
                .map(|v| format!("{v:+.3}"))
                .unwrap_or_else(|| "n/a".into()),
        })
        .collect()
}

fn conclusions_section(r: &Results) -> Section {
    let mut t = Table::new(
        "conclusions",
        "The paper's conclusions, checked against this run",
        &["conclusion of the paper", "ours", "verdict"],
    );
    let all: Vec<Claim> = claims::conclusions(r);
    let mut confirmed = Vec::new();
    let mut refuted = Vec::new();
    for c in &all {
        t.rows.push(vec![
            Cell::new(c.statement.clone()),
            Cell::new(evidence(&c.ours)),
            if c.agrees {
                Cell::new("confirmed")
            } else {
                Cell::flagged("not confirmed")
            },
        ]);
        if c.agrees {
            confirmed.push(c.statement.clone());
        } else {
            refuted.push(c.statement.clone());
        }
    }
    let blocks = vec![
        para("Each conclusion of the paper (sections 4–6) tested on this run's results."),
        Block::Table(t),
        Block::List(vec![
            format!(
                "Confirmed by our model ({}): {}",
                confirmed.len(),
                if confirmed.is_empty() {
                    "none".into()
                } else {
                    confirmed.join(" ")
                }
            ),
            format!(
                "Not confirmed ({}): {}",
                refuted.len(),
                if refuted.is_empty() {
                    "none".into()
                } else {
                    refuted.join(" ")
                }
            ),
        ]),
    ];
    Section {
        id: "conclusions".into(),
        title: "Which conclusions our model confirms".into(),
        blocks,
    }
}

fn assumptions_section(r: &Results) -> Section {
    let mut model = Table::new(
        "model-assumptions",
        "MODEL.md §6: parameters the paper does not give (assumptions, fitted to Tables 5–8)",
        &["key", "value used", "MODEL.md default", "unit", "meaning"],
    );
    for (key, default) in MODEL_DEFAULTS {
        let used = r.config.get(key).unwrap_or(f64::NAN);
        let spec = key_spec(key);
        model.rows.push(vec![
            Cell::new(key),
            if used == default {
                Cell::new(num(used))
            } else {
                Cell::flagged(format!("{} (changed)", num(used)))
            },
            Cell::new(num(default)),
            Cell::new(spec.map(|s| s.unit).unwrap_or("")),
            Cell::new(spec.map(|s| s.meaning).unwrap_or("")),
        ]);
    }
    let mut params = Table::new(
        "parameters",
        "Every parameter of the run (the config; optimised designs change only their optimised keys)",
        &["key", "value", "unit", "meaning"],
    );
    for (key, value) in r.config.values() {
        let spec = key_spec(&key);
        params.row(vec![
            key.clone(),
            match value {
                ParamValue::Number(v) => num(v),
                ParamValue::Text(t) => t,
            },
            spec.map(|s| s.unit.to_string()).unwrap_or_default(),
            spec.map(|s| s.meaning.to_string()).unwrap_or_default(),
        ]);
    }
    let b = &r.budget;
    let mut run = Table::new(
        "run-settings",
        "Seeds and budget of this run",
        &["setting", "value"],
    );
    for (k, v) in [
        (
            "seed (Morris trajectories and bootstrap)",
            r.seed.to_string(),
        ),
        (
            "budget",
            if r.quick {
                "quick".into()
            } else {
                "full".into()
            },
        ),
        ("Morris trajectories r", b.morris_trajectories.to_string()),
        ("Morris levels p", r.sensitivity.settings.levels.to_string()),
        ("GA population (single objective)", b.population.to_string()),
        ("GA generations", b.generations.to_string()),
        ("GA seed", r.seed.to_string()),
        ("compass polish first step (unit box)", num(b.polish_step)),
        ("compass search final step (unit box)", num(b.tolerance)),
        ("NSGA-II population", b.nsga_population.to_string()),
        ("NSGA-II generations", b.nsga_generations.to_string()),
        ("NSGA-II seed", r.seed.to_string()),
        (
            "linear-vs-nonlinear seeds (first = the seed)",
            b.sim_seeds.to_string(),
        ),
        (
            "linear-vs-nonlinear record length per seed, s",
            num(b.sim_duration),
        ),
        (
            "spectrum frequencies per curve",
            b.spectra_points.to_string(),
        ),
        (
            "frequency band of the indices",
            format!(
                "{}–{} Hz",
                num(r.config.band.f_min),
                num(r.config.band.f_max)
            ),
        ),
    ] {
        run.row(vec![k.to_string(), v]);
    }
    Section {
        id: "assumptions".into(),
        title: "Model assumptions, parameters and seeds".into(),
        blocks: vec![
            para("Decisions of MODEL.md where the paper is ambiguous, inconsistent or silent (MODEL.md wins):"),
            Block::List(DECISIONS.iter().map(|d| d.to_string()).collect()),
            Block::Table(model),
            Block::Table(run),
            Block::Table(params),
        ],
    }
}

fn files_section() -> Section {
    Section {
        id: "files".into(),
        title: "Files".into(),
        blocks: vec![Block::List(vec![
            "report.md — this report in Markdown, with the same tables; figures/<id>.svg — every figure.".into(),
            "tables/<id>.csv — every table of the report.".into(),
            "designs.csv — every initial and optimised design with its indices; pareto_front.csv — the front, X1–X3 marked.".into(),
            "sensitivity/ — Morris design points and outputs (samples.csv, design.json), indices (morris.csv, morris.json), charts.".into(),
            "spectra/ — PSD and |H| tables of every design in the figures.".into(),
            "results.json — the results in one file; run.json — seed, wall time and the list of files.".into(),
        ])],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::relative_difference;
    use crate::format::percent_value;

    #[test]
    fn peaks_of_two_resonances() {
        let f: Vec<f64> = (1..2000).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = f
            .iter()
            .map(|&x| {
                1.0 / (1.0 + ((x - 1.2) / 0.1).powi(2)) + 0.5 / (1.0 + ((x - 10.0) / 0.5).powi(2))
            })
            .collect();
        let p = peaks(&f, &y, 0.5, 20.0);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!((p[0].0 - 1.2).abs() < 0.02 && (p[1].0 - 10.0).abs() < 0.05);
    }

    #[test]
    fn relative_difference_is_signed() {
        assert_eq!(
            relative_difference(1.1, 1.0).map(|d| (d * 10.0).round()),
            Some(1.0)
        );
        assert_eq!(percent_value(22.58), "22.58 %");
    }
}
