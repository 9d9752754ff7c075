//! The paper's reported numbers (Guo et al., Electronics 2023, 12, 891), in one place:
//! Tables 3–8 and the claims of the text, each value as printed. Every command and every
//! comparison in the report reads from here: the sensitivity defaults and Table 4
//! (`sensitivity`), the design ranges and Tables 5–7 (`optimize`), Table 8 (`pareto`) and
//! the `reproduce` report.

/// Config keys of the three optimised HIIRS parameters, in the paper's order (R, D_c, q_m).
pub const HIIRS_KEYS: [&str; 3] = [
    "hiirs.external_resistance",
    "hiirs.cylinder_bore",
    "hiirs.motor_displacement",
];

/// Table 5 / 6 variation ranges of the three HIIRS parameters (R, D_c, q_m).
pub const HIIRS_RANGES: [(f64, f64); 3] = [(0.5, 300.0), (1e-2, 7e-2), (5e-6, 1e-4)];

/// Table 5 / 6 range of the TS and ARB damping coefficient `c_e`, N·s/m.
pub const DAMPING_RANGE: (f64, f64) = (1000.0, 10_000.0);

/// Table 5 / 6 range of the anti-roll bar stiffness `k_a`, N·m/rad.
pub const ARB_STIFFNESS_RANGE: (f64, f64) = (1e4, 5e4);

/// Table 3: the nine screened parameters (config key) and their variation ranges (lower,
/// upper, SI units), in the table's order.
pub const TABLE3: [(&str, f64, f64); 9] = [
    ("hiirs.hp_precharge_pressure", 1e5, 3e6),
    ("hiirs.hp_precharge_volume", 1e-4, 1e-3),
    ("hiirs.lp_precharge_pressure", 1e5, 3e6),
    ("hiirs.lp_precharge_volume", 1e-4, 1e-3),
    ("hiirs.external_resistance", 0.5, 300.0),
    ("hiirs.cylinder_bore", 0.01, 0.07),
    ("hiirs.motor_displacement", 5e-6, 1e-4),
    ("hiirs.pipe_diameter", 0.01, 0.03),
    ("hiirs.system_pressure", 1e5, 3e6),
];

/// The Table 4 row (config key, symbol, shares for J1, J2, J3) of a key; a compile-time
/// error when used in a constant with a key Table 4 does not list.
pub const fn table4_row(key: &str) -> (&'static str, &'static str, [f64; 3]) {
    let mut i = 0;
    while i < TABLE4.len() {
        if same_str(TABLE4[i].0, key) {
            return TABLE4[i];
        }
        i += 1;
    }
    panic!("not a Table 4 parameter")
}

/// String equality usable in constants.
const fn same_str(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Table 4: parameter (config key, symbol) and its sensitivity share for J1, J2, J3, in the
/// table's column order.
pub const TABLE4: [(&str, &str, [f64; 3]); 9] = [
    ("hiirs.cylinder_bore", "D_c", [0.7907, 0.8462, 0.1466]),
    ("hiirs.motor_displacement", "q_m", [0.0544, 0.0343, 0.1405]),
    ("hiirs.external_resistance", "R", [0.0444, 0.0293, 0.6325]),
    ("hiirs.pipe_diameter", "D_p", [0.0335, 0.0263, 0.0054]),
    ("hiirs.system_pressure", "P", [0.0124, 0.0124, 0.0153]),
    (
        "hiirs.hp_precharge_pressure",
        "P_ph",
        [0.0206, 0.0165, 0.0146],
    ),
    ("hiirs.hp_precharge_volume", "V_ph", [0.014, 0.0107, 0.0116]),
    (
        "hiirs.lp_precharge_pressure",
        "P_pl",
        [0.014, 0.0126, 0.0179],
    ),
    ("hiirs.lp_precharge_volume", "V_pl", [0.016, 0.0115, 0.0156]),
];

/// The paper's three most sensitive parameters, J1/J2 order (§4.2): D_c, q_m, R.
pub const TOP3_J1_J2: [&str; 3] = ["D_c", "q_m", "R"];
/// The paper's order for J3: R, D_c, q_m.
pub const TOP3_J3: [&str; 3] = ["R", "D_c", "q_m"];
/// "The cumulative sensitivity of the three parameters … accounted for more than 90 %".
pub const TOP3_CUMULATIVE: f64 = 0.90;

/// Initial (index 0) and optimised (index 1) values of one suspension in Table 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RideRow {
    /// Bounce acceleration RMS (weighted), m/s².
    pub bounce: [f64; 2],
    /// Roll acceleration RMS (weighted), rad/s².
    pub roll: [f64; 2],
    /// Total weighted acceleration RMS J1, m/s².
    pub j1: [f64; 2],
}

/// Table 5, HIIRS rows.
pub const T5_HIIRS: RideRow = RideRow {
    bounce: [1.5155, 0.7338],
    roll: [0.5762, 0.4807],
    j1: [1.6628, 0.7938],
};
/// Table 5, TS rows.
pub const T5_TS: RideRow = RideRow {
    bounce: [1.6205, 0.9567],
    roll: [0.5880, 0.5855],
    j1: [1.6866, 1.0254],
};
/// Table 5, ARB rows.
pub const T5_ARB: RideRow = RideRow {
    bounce: [1.6205, 0.9541],
    roll: [0.5060, 0.3416],
    j1: [1.6515, 0.9781],
};

/// Table 5 optimised HIIRS parameters (R Ω, D_c m, q_m m³/rev).
pub const T5_HIIRS_PARAMS: [f64; 3] = [203.0, 3.6e-2, 7.3e-5];
/// Table 5 optimised TS damping, N·s/m.
pub const T5_TS_DAMPING: f64 = 2438.0;
/// Table 5 optimised ARB stiffness (N·m/rad) and damping (N·s/m).
pub const T5_ARB_PARAMS: [f64; 2] = [4.7441e4, 2282.3];

/// Table 6 optimised HIIRS parameters (R, D_c, q_m).
pub const T6_HIIRS_PARAMS: [f64; 3] = [162.0, 4.3e-2, 9.2e-6];
/// Table 6 optimised TS damping.
pub const T6_TS_DAMPING: f64 = 8541.0;
/// Table 6 optimised ARB stiffness and damping (the stiffness lies outside its own range).
pub const T6_ARB_PARAMS: [f64; 2] = [7.5898e4, 9309.3];
/// Table 6 tire dynamic load RMS J2, initial and optimised, HIIRS.
pub const T6_HIIRS_J2: [f64; 2] = [2369.1, 2172.2];
/// Table 6, TS.
pub const T6_TS_J2: [f64; 2] = [3150.9, 2696.9];
/// Table 6, ARB.
pub const T6_ARB_J2: [f64; 2] = [3110.5, 2646.1];
/// Text of §5.1.2: J2 of TS and ARB decreases by 14.42 % and 14.93 % when optimised.
pub const T6_J2_DECREASE: [f64; 2] = [14.42, 14.93];

/// Table 7: J1 and J2 of the HIIRS optimised for ride comfort (index 0) and for road
/// holding (index 1).
pub const T7_J1: [f64; 2] = [0.7938, 1.2236];
/// Table 7 J2.
pub const T7_J2: [f64; 2] = [2935.3, 2172.2];

/// §5.1.2 summary: ride comfort improvement of the optimised HIIRS over the optimised TS
/// and ARB, %.
pub const RIDE_IMPROVEMENT: [f64; 2] = [22.58, 18.41];
/// §5.1.2 summary: road holding improvement over the optimised TS and ARB, %.
pub const ROAD_IMPROVEMENT: [f64; 2] = [19.46, 17.91];

/// §5.1.1: roll acceleration RMS of HIIRS and ARB optimised for roll, rad/s².
pub const ROLL_OPTIMUM: [f64; 2] = [0.168, 0.1705];
/// §5.1.1: "the anti-roll ability of the optimized HIIRS could be 1.47 % higher".
pub const ROLL_ADVANTAGE: f64 = 1.47;

/// One Pareto solution of Table 8.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParetoPoint {
    /// R Ω, D_c m, q_m m³/rev.
    pub params: [f64; 3],
    /// Bounce acceleration RMS.
    pub bounce: f64,
    /// Roll acceleration RMS.
    pub roll: f64,
    /// J1.
    pub j1: f64,
    /// J2.
    pub j2: f64,
    /// J3, W.
    pub j3: f64,
}

/// Table 8: X1 (best ride comfort), X2 (best road holding), X3 (most power).
pub const TABLE8: [ParetoPoint; 3] = [
    ParetoPoint {
        params: [4.5208, 0.039, 1e-4],
        bounce: 0.7757,
        roll: 0.4699,
        j1: 0.8294,
        j2: 2600.0,
        j3: 83.73,
    },
    ParetoPoint {
        params: [3.86, 0.0412, 1e-4],
        bounce: 0.9050,
        roll: 0.4769,
        j1: 0.95,
        j2: 2353.7,
        j3: 175.8,
    },
    ParetoPoint {
        params: [5.1703, 0.0388, 2.73e-5],
        bounce: 0.9050,
        roll: 0.4769,
        j1: 0.9494,
        j2: 2393.6,
        j3: 255.1,
    },
];

/// §5.2: maximum harvested power on the front, W.
pub const MAX_POWER: f64 = 255.1;
/// §5.2: ride comfort and road holding improvements over the optimised TS, %.
pub const PARETO_IMPROVEMENT: [f64; 2] = [7.35, 11.25];
/// §5.2: (J1, J2) conflict, (J1, J3) conflict, (J2, J3) do not conflict.
pub const CONFLICTS: [(&str, &str, bool); 3] =
    [("J1", "J2", true), ("J1", "J3", true), ("J2", "J3", false)];

/// Whether the paper finds the two indices in conflict on its front (§5.2), if it says.
pub fn conflict(a: crate::Index, b: crate::Index) -> Option<bool> {
    CONFLICTS
        .iter()
        .find(|(x, y, _)| {
            (*x == a.symbol() && *y == b.symbol()) || (*x == b.symbol() && *y == a.symbol())
        })
        .map(|&(_, _, c)| c)
}

/// Fig. 11b: first roll-acceleration peak of the optimised HIIRS and of the TS, Hz.
pub const ROLL_PEAK_HZ: [f64; 2] = [3.1, 2.6];
/// Fig. 7: the extra tire-load peak of the optimised HIIRS, Hz (Fig. 11c: 3.2–3.6 Hz).
pub const EXTRA_TIRE_PEAK_HZ: f64 = 3.6;
/// Fig. 7: number of peaks of the HIIRS tire-load PSD (one more than TS and ARB).
pub const HIIRS_TIRE_PEAKS: usize = 3;

/// Table 5 / 6 "Initial" HIIRS parameters (R, D_c, q_m).
pub const INITIAL_HIIRS_PARAMS: [f64; 3] = [10.0, 5e-2, 2e-5];
/// Table 5 / 6 initial damping of TS and ARB, N·s/m.
pub const INITIAL_DAMPING: f64 = 3800.0;
/// Table 5 / 6 initial anti-roll bar stiffness, N·m/rad.
pub const INITIAL_ARB_STIFFNESS: f64 = 3.5e4;
