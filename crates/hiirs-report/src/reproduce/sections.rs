//! Builds the report's sections from the results and their [`Claims`]: the tables compare
//! our values with [`paper`]'s, the captions quote the claims (the paper's statement, our
//! evidence and whether they agree). Every verdict is the claims'; nothing is decided here.

use hiirs_config::key_spec;
use hiirs_config::ParamValue;
use hiirs_model::SuspensionKind;
use hiirs_spectra::ResponseSpectra;

use hiirs_study::paper;
use hiirs_study::reproduce::claims::figures::parameter_ratios;
use hiirs_study::reproduce::claims::{Claim, Claims, Part};
use hiirs_study::reproduce::{Design, Results, ARB_KEYS, TS_KEY};
use hiirs_study::sensitivity::short_name;
use hiirs_study::StudyError;

use crate::chart::{
    cumulative_shares, grouped_bars, scatter2d, scatter3d, BarChart, Chart, Series,
    SeriesLabelPosition,
};
use crate::doc::{Block, Cell, Document, Figure, Section, Table};
use crate::format::{number as num, paper_number as paper_num};

type Named = (String, ResponseSpectra);

/// docs/model.md §6: the parameters the paper does not give, with their pinned defaults.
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

/// The decisions of the model specification (docs/model.md) where it departs from, or fills in, the paper.
pub const DECISIONS: [&str; 10] = [
    "M, K, C are built from the strut geometry: the paper's K[2,2] reads k_sr + k_sl, it must be k_sr + k_tr (docs/model.md §1).",
    "The anti-roll bar mount distance l_a, which the paper never gives, is 1.25 m (docs/model.md §1).",
    "The road cross-spectrum uses the modified Bessel function of the second kind K_w; the road class C roughness is c = 2.56e-6 (docs/model.md §2).",
    "The tables' bounce and roll acceleration RMS values are the frequency-weighted RMS values (docs/model.md §3).",
    "The matrix printed as Eq. 4 is the admittance; the impedance Z of Eq. 8 is its inverse; the paper's Z_A is −Z_gas in its own sign convention (docs/model.md §4).",
    "J3 is k_P times the mean-square motor flow of the shared, rectified motor (E[(|Q_l| + |Q_r|)^2] for jointly Gaussian flows); the printed \"average flow\" is dimensionally wrong (docs/model.md §5).",
    "Hydraulic parameters the paper does not give are the docs/model.md §6 defaults listed below, fitted to the paper's HIIRS results; they are assumptions.",
    "Table 5's \"Initial\" column is inconsistent with its optimised columns; the model is not tuned to it (docs/model.md §7).",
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

/// `{label}. {the paper's statement} {lead} {our evidence} — {subject}agrees with the paper.`
fn caption(label: &str, lead: &str, claim: &Claim, subject: &str) -> String {
    format!(
        "{label}. {} {lead} {} — {subject}{} with the paper.",
        claim.statement,
        evidence(&claim.ours),
        yes(claim.agrees)
    )
}

/// The figure `id` with the caption of its claim (same id).
fn claim_figure(claims: &Claims, id: &str, label: &str, svg: String) -> Result<Block, StudyError> {
    Ok(figure(
        id,
        caption(label, "Ours:", claims.get(id)?, ""),
        svg,
    ))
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

/// A row of a claims table: the claim, our value, the paper's and their difference.
fn claim_row(t: &mut Table, claims: &Claims, id: &str) -> Result<(), StudyError> {
    let c = claims.get(id)?;
    t.compare(&[&c.statement], c.number().unwrap_or(f64::NAN), c.paper);
    Ok(())
}

/// The whole document.
pub fn document(r: &Results) -> Result<Document, StudyError> {
    let claims = Claims::of(r)?;
    let sections = vec![
        initial_section(r),
        sensitivity_section(r, &claims)?,
        ride_section(r, &claims)?,
        road_section(r, &claims)?,
        pareto_section(r, &claims)?,
        super::passive::section(r)?,
        nonlinear_section(r),
    ];
    let mut sections = sections;
    sections.extend(super::physical::section(r)?);
    sections.extend([
        conclusions_section(&claims),
        assumptions_section(r),
        files_section(),
    ]);
    Ok(Document {
        title: "HIIRS: reproduction of Guo et al., Electronics 2023, 12, 891".into(),
        intro: vec![
            format!(
                "Generated by `hiirs reproduce` ({} budget, seed {}). Every table shows our value, the paper's value and the relative difference (ours − paper)/|paper|; differences above 10 % are marked ⚠. Every figure's caption states what the paper's figure shows and whether ours agrees; the statements are computed from this run's results.",
                if r.quick { "quick" } else { "full" },
                r.seed
            ),
            "The model is pinned down by its specification, docs/model.md: where it departs from the paper, it wins (see Model assumptions). docs/model.md §7 expects the HIIRS absolute J1 values, the Morris ranking and the HIIRS-vs-TS margins to differ from the paper's; those differences are findings, not tuning targets.".into(),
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
            para("The three suspensions at the config's values. docs/model.md §7: Table 5's \"Initial\" column is inconsistent with its optimised columns (TS at 3800 N·s/m gives J1 ≈ 1.06, the paper prints 1.6866), so large differences in the J1 rows are expected."),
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

fn sensitivity_section(r: &Results, claims: &Claims) -> Result<Section, StudyError> {
    let s = &r.sensitivity.settings;
    let mut blocks = vec![
        para(format!(
            "Morris screening of the nine Table 3 parameters on their Table 3 ranges (uniform): r = {} trajectories, p = {} levels, {} evaluations, seed {}. The paper's \"sensitivity\" is the share μ*/Σμ*.",
            s.trajectories,
            s.levels,
            s.evaluations(),
            s.seed
        )),
        Block::Table(table_4(r)),
    ];
    for o in 0..r.sensitivity.objectives.len() {
        blocks.push(fig_4(r, claims, o)?);
    }
    Ok(Section {
        id: "sensitivity".into(),
        title: "Sensitivity: Morris screening (Table 4, Fig. 4)".into(),
        blocks,
    })
}

/// Table 4: our Morris shares and ranks against the paper's.
fn table_4(r: &Results) -> Table {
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
    }
    t
}

/// Fig. 4a–c: the shares of objective `o`, ours and the paper's, with the three claims on
/// its top three parameters.
fn fig_4(r: &Results, claims: &Claims, o: usize) -> Result<Block, StudyError> {
    let s = &r.sensitivity.settings;
    let objective = r.sensitivity.objectives[o];
    let paper_row = objective.paper_row().unwrap_or(o);
    let mut sorted = r.sensitivity.morris_rows(o).unwrap_or_default();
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
    let id = format!("fig-4{}", ['a', 'b', 'c'][o.min(2)]);
    let set = claims.get(&format!("{id}-top-three"))?;
    let order = claims.get(&format!("{id}-order"))?;
    let share = claims.get(&format!("{id}-cumulative"))?;
    let paper_statement = lower_first(&set.statement);
    let caption = format!(
        "Fig. 4{} ({}). The paper's Fig. 4 shows each parameter's share with the cumulative share (here ours and the paper's side by side, in our rank order): {} Ours: the top three are {} with {} cumulative — the set {}, the order {}, the cumulative share {} {:.0} %.",
        &id[5..],
        objective.symbol(),
        paper_statement,
        evidence(&set.ours),
        evidence(&share.ours),
        yes(set.agrees),
        yes(order.agrees),
        if share.agrees { "exceeds" } else { "does not exceed" },
        100.0 * share.paper.unwrap_or(f64::NAN),
    );
    Ok(figure(&id, caption, svg))
}

/// `text` with its first letter in lower case (a statement quoted inside a sentence).
fn lower_first(text: &str) -> String {
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => String::new(),
    }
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

fn ride_section(r: &Results, claims: &Claims) -> Result<Section, StudyError> {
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
    let (h, a) = (&r.roll[0], &r.roll[1]);
    let roll_text = format!(
        "Roll optima: HIIRS at R = {} Ω, D_c = {} m, q_m = {} m³/rev; ARB at k_a = {} N·m/rad, c_e = {} N·s/m (both within the Table 5 ranges).",
        num(h.value(paper::HIIRS_KEYS[0])), num(h.value(paper::HIIRS_KEYS[1])), num(h.value(paper::HIIRS_KEYS[2])),
        num(a.value(ARB_KEYS[0])), num(a.value(ARB_KEYS[1])),
    );
    let fig5b = claims.get("fig-5b")?;
    Ok(Section {
        id: "ride".into(),
        title: "Ride comfort optimisation (Table 5, Figs. 5–6, §5.1.1)".into(),
        blocks: vec![
            para(format!(
                "Each suspension's J1 minimised over its Table 5 variables (TS: c_e; ARB: k_a, c_e; HIIRS: R, D_c, q_m) by the genetic algorithm of `hiirs optimize` (population {}, {} generations, seed {}; R searched in log space), its best design then polished by a compass search down to a unit step of {}.",
                r.budget.population, r.budget.generations, r.seed, num(r.budget.tolerance)
            )),
            Block::Table(table_5(r)),
            claim_figure(claims, "fig-5a", "Fig. 5a", fig_5a(r)?)?,
            figure(
                "fig-5b",
                format!("Fig. 5b. {} Ours (optimised/initial): {}.", fig5b.statement, evidence(&fig5b.ours)),
                fig_5b(r)?,
            ),
            claim_figure(claims, "fig-6a", "Fig. 6a", fig6a)?,
            claim_figure(claims, "fig-6b", "Fig. 6b", fig6b)?,
            Block::Table(roll_table(r, claims)?),
            para(roll_text),
        ],
    })
}

/// Table 5: the ride-comfort optima against the paper's.
fn table_5(r: &Results) -> Table {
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
        let rows = [
            (
                "Bounce acceleration RMS",
                init.bounce_acceleration,
                d.indices.bounce_acceleration,
                p.bounce[1],
            ),
            (
                "Roll acceleration RMS",
                init.roll_acceleration,
                d.indices.roll_acceleration,
                p.roll[1],
            ),
            (
                "Total weighted acceleration RMS",
                init.ride_comfort,
                d.indices.ride_comfort,
                p.j1[1],
            ),
        ];
        for (name, initial, ours, theirs) in rows {
            t.compare(
                &[&format!("{name} of {k}"), "", &num(initial)],
                ours,
                Some(theirs),
            );
        }
    }
    t
}

const KINDS: [SuspensionKind; 3] = [
    SuspensionKind::Ts,
    SuspensionKind::Arb,
    SuspensionKind::Hiirs,
];

/// Fig. 5a: J1 of the three suspensions, initial and optimised, ours and the paper's.
fn fig_5a(r: &Results) -> Result<String, StudyError> {
    let o = &r.ride;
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
    let series = |f: &dyn Fn(SuspensionKind) -> f64| KINDS.iter().map(|&k| f(k)).collect();
    grouped_bars(
        "J1 before and after ride-comfort optimisation",
        &KINDS
            .iter()
            .map(|k| k.label().to_string())
            .collect::<Vec<_>>(),
        &[
            (
                "initial (ours)".into(),
                series(&|k| initial_of(r, k).indices.ride_comfort),
            ),
            (
                "optimised (ours)".into(),
                series(&|k| opt(k).indices.ride_comfort),
            ),
            ("initial (paper)".into(), series(&|k| paper_row(k).j1[0])),
            ("optimised (paper)".into(), series(&|k| paper_row(k).j1[1])),
        ],
        "J1, m/s²",
    )
}

/// Fig. 5b: the optimised parameters relative to their initial values.
fn fig_5b(r: &Results) -> Result<String, StudyError> {
    let (names, ours, theirs) = parameter_ratios(r);
    grouped_bars(
        "Optimised parameters relative to their initial values",
        &names.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
        &[
            ("ours".into(), ours.to_vec()),
            ("paper".into(), theirs.to_vec()),
        ],
        "optimised / initial",
    )
}

/// §5.1.1: the roll-acceleration optima of the HIIRS and the ARB.
fn roll_table(r: &Results, claims: &Claims) -> Result<Table, StudyError> {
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
    claim_row(&mut roll, claims, "hiirs-roll-advantage")?;
    Ok(roll)
}

fn road_section(r: &Results, claims: &Claims) -> Result<Section, StudyError> {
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
    let mut single = Table::new(
        "claims-single",
        "Claims of §5.1: improvements of the optimised suspensions, %",
        &["claim", "ours", "paper", "difference"],
    );
    for id in [
        "ride-comfort-hiirs-vs-ts",
        "ride-comfort-hiirs-vs-arb",
        "road-holding-hiirs-vs-ts",
        "road-holding-hiirs-vs-arb",
        "ts-road-holding-decrease",
        "arb-road-holding-decrease",
    ] {
        claim_row(&mut single, claims, id)?;
    }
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
            Block::Table(table_6(r)),
            Block::Table(table_7(r)),
            Block::Table(single),
            claim_figure(claims, "fig-7", "Fig. 7", fig7)?,
            claim_figure(claims, "fig-8", "Fig. 8", fig8)?,
        ],
    })
}

/// Table 6: the road-holding optima against the paper's.
fn table_6(r: &Results) -> Table {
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
    t
}

/// Table 7: the HIIRS optimised for ride comfort and for road holding.
fn table_7(r: &Results) -> Table {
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
    t7
}

fn pareto_section(r: &Results, claims: &Claims) -> Result<Section, StudyError> {
    let f = &r.front;
    let mut front_claims = Table::new(
        "claims-front",
        "Claims of §5.2 about the front",
        &["claim", "ours", "paper", "difference"],
    );
    for id in [
        "front-maximum-power",
        "x3-ride-comfort-vs-ts",
        "x3-road-holding-vs-ts",
    ] {
        claim_row(&mut front_claims, claims, id)?;
    }
    let points = front_points(r);
    let highlighted = picks(r);
    let fig9 = scatter3d(
        "Pareto front in the objective space",
        ["J1, m/s²", "J2, N", "J3, W"],
        &points,
        &highlighted,
    )?;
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
        Block::Table(table_8(r)),
        Block::Table(front_claims),
        Block::Table(conflicts_table(claims)?),
        claim_figure(claims, "fig-9", "Fig. 9", fig9)?,
    ];
    blocks.extend(fig_10(r, claims)?);
    blocks.extend(fig_11(r, claims)?);
    Ok(Section {
        id: "pareto".into(),
        title: "Three-objective front (Table 8, Figs. 9–11)".into(),
        blocks,
    })
}

/// Table 8: X1, X2, X3 against the paper's.
fn table_8(r: &Results) -> Table {
    let mut t = Table::new(
        "table-8",
        "Table 8: the front's best ride comfort (X1), best road holding (X2) and most power (X3)",
        &["point", "quantity", "ours", "paper", "difference"],
    );
    for (k, pp) in paper::TABLE8.iter().enumerate() {
        let (p, i) = r.front.pick(k);
        let name = format!("X{}", k + 1);
        let rows = [
            ("Resistance R, Ω", p[0], pp.params[0]),
            (
                "Inner diameter of hydraulic cylinder D_c, m",
                p[1],
                pp.params[1],
            ),
            (
                "Displacement of hydraulic motor q_m, m³/rev",
                p[2],
                pp.params[2],
            ),
            (
                "Bounce acceleration RMS, m/s²",
                i.bounce_acceleration,
                pp.bounce,
            ),
            (
                "Roll acceleration RMS, rad/s²",
                i.roll_acceleration,
                pp.roll,
            ),
            ("Total acceleration RMS J1, m/s²", i.ride_comfort, pp.j1),
            ("Tire dynamic load RMS J2, N", i.road_holding, pp.j2),
            ("Energy-harvesting power J3, W", i.harvested_power, pp.j3),
        ];
        for (quantity, ours, theirs) in rows {
            t.compare(&[&name, quantity], ours, Some(theirs));
        }
    }
    t
}

/// The conflicts table: Spearman's ρ of each pair on the front, our verdict and the paper's.
fn conflicts_table(claims: &Claims) -> Result<Table, StudyError> {
    let mut conflicts = Table::new(
        "conflicts",
        "Trade-offs on the front (Fig. 10): Spearman's rank correlation between the objectives over the non-dominated designs",
        &["pair", "Spearman ρ", "ours", "paper", "agrees"],
    );
    let text = |c: bool| if c { "conflict" } else { "no conflict" };
    for c in &claims.correlations {
        let Some(paper_conflict) = paper::conflict(c.a, c.b) else {
            continue;
        };
        let (a, b) = (c.a.symbol(), c.b.symbol());
        let claim = claims.get(&format!(
            "{}-{}-conflict",
            a.to_lowercase(),
            b.to_lowercase()
        ))?;
        conflicts.rows.push(vec![
            Cell::new(format!("{a}–{b}")),
            Cell::new(evidence(&[Part::Signed(c.spearman)])),
            Cell::new(c.conflict.map(text).unwrap_or("n/a")),
            Cell::new(text(paper_conflict)),
            if claim.agrees {
                Cell::new("yes")
            } else {
                Cell::flagged("no ⚠")
            },
        ]);
    }
    Ok(conflicts)
}

/// The front's designs as (J1, J2, J3).
fn front_points(r: &Results) -> Vec<[f64; 3]> {
    r.front
        .indices
        .iter()
        .map(|i| [i.ride_comfort, i.road_holding, i.harvested_power])
        .collect()
}

/// X1, X2, X3 as named (J1, J2, J3).
fn picks(r: &Results) -> Vec<(String, [f64; 3])> {
    let points = front_points(r);
    (0..3)
        .map(|k| (format!("X{}", k + 1), points[r.front.picks[k]]))
        .collect()
}

/// Fig. 10a–c: the front projected on J1–J2, J1–J3 and J2–J3.
fn fig_10(r: &Results, claims: &Claims) -> Result<Vec<Block>, StudyError> {
    let points = front_points(r);
    let highlighted = picks(r);
    let symbols = ["J1", "J2", "J3"];
    let labels = ["J1, m/s²", "J2, N", "J3, W"];
    let mut blocks = Vec::new();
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
        let id = format!("fig-10{letter}");
        blocks.push(claim_figure(claims, &id, &format!("Fig. 10{letter}"), svg)?);
    }
    Ok(blocks)
}

/// Fig. 11a–d: the spectra of the optimised TS and X1–X3, and their harvested power.
fn fig_11(r: &Results, claims: &Claims) -> Result<Vec<Block>, StudyError> {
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
    let fig11d = grouped_bars(
        "Harvested power J3 of X1, X2, X3",
        &["X1".to_string(), "X2".to_string(), "X3".to_string()],
        &[
            (
                "ours".into(),
                (0..3).map(|k| r.front.pick(k).1.harvested_power).collect(),
            ),
            ("paper".into(), paper::TABLE8.iter().map(|p| p.j3).collect()),
        ],
        "J3, W",
    )?;
    let lead = "Ours, first bounce peak from largest:";
    Ok(vec![
        figure(
            "fig-11a",
            caption("Fig. 11a", lead, claims.get("fig-11a")?, ""),
            fig11a,
        ),
        claim_figure(claims, "fig-11b", "Fig. 11b", fig11b)?,
        claim_figure(claims, "fig-11c", "Fig. 11c", fig11c)?,
        figure(
            "fig-11d",
            caption("Fig. 11d", "Ours:", claims.get("fig-11d")?, "the order "),
            fig11d,
        ),
    ])
}

fn nonlinear_section(r: &Results) -> Section {
    let blocks = match &r.nonlinear {
        None => vec![para(
            "Skipped by this budget: the linear model's shared-motor simplification (docs/model.md §5) is not checked in this run.",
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
                    "The initial TS and HIIRS simulated in the time domain (crates/hiirs-sim: check-valve rectifiers, gas accumulators, one shared motor–generator) on {} seeded road realisations of {} s each (seeds {}–{}), against the linear model's indices. The linear model gives each side its own motor impedance (docs/model.md §5); the nonlinear model is the judge of that simplification. Worst energy-balance residual: TS {}, HIIRS {}.",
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
            Part::Frequency(f) => crate::format::frequency_hz(*f),
            Part::Fixed { value, decimals } => crate::format::fixed(*value, *decimals),
        })
        .collect()
}

/// A claim as a row of a verdict table: the statement, our evidence, "confirmed" or a
/// flagged "not confirmed".
pub fn verdict_row(c: &Claim) -> Vec<Cell> {
    vec![
        Cell::new(c.statement.clone()),
        Cell::new(evidence(&c.ours)),
        if c.agrees {
            Cell::new("confirmed")
        } else {
            Cell::flagged("not confirmed")
        },
    ]
}

fn conclusions_section(claims: &Claims) -> Section {
    let mut t = Table::new(
        "conclusions",
        "The paper's conclusions, checked against this run",
        &["conclusion of the paper", "ours", "verdict"],
    );
    let mut confirmed = Vec::new();
    let mut refuted = Vec::new();
    for c in &claims.conclusions {
        t.rows.push(verdict_row(c));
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
        "docs/model.md §6: parameters the paper does not give (assumptions, fitted to Tables 5–8)",
        &["key", "value used", "default", "unit", "meaning"],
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
            para("Decisions of the model specification (docs/model.md) where the paper is ambiguous, inconsistent or silent:"),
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

    #[test]
    fn relative_difference_is_signed() {
        assert_eq!(
            relative_difference(1.1, 1.0).map(|d| (d * 10.0).round()),
            Some(1.0)
        );
        assert_eq!(
            relative_difference(0.9, -1.0).map(|d| (d * 10.0).round()),
            Some(19.0)
        );
    }

    #[test]
    fn a_caption_quotes_the_statement_the_evidence_and_the_verdict() {
        let claim = Claim {
            id: "fig-11d".into(),
            statement: "The paper's Fig. 11d: the power rises.".into(),
            ours: vec![
                Part::Number(1.0),
                Part::Text(" W, ".into()),
                Part::Frequency(3.6),
            ],
            paper: None,
            agrees: false,
        };
        assert_eq!(
            caption("Fig. 11d", "Ours:", &claim, "the order "),
            "Fig. 11d. The paper's Fig. 11d: the power rises. Ours: 1 W, 3.60 Hz — the order does not agree with the paper."
        );
        assert_eq!(lower_first("For J1"), "for J1");
    }
}
