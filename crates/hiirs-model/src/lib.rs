//! Physics of the roll-plane half-car of Guo et al. (Electronics 2023, 12, 891) with three
//! suspensions: the traditional spring–damper suspension (TS, Eq. 11), the same with an
//! anti-roll bar (ARB, Eq. 14) and the hydraulic integrated interconnected regenerative
//! suspension (HIIRS), the last by the hydraulic impedance (transfer-matrix) method
//! (Eqs. 1–10 and Table 2). A fourth strut, a general passive network ([`passive`]), bounds
//! what any passive linear strut could do on the car.
//!
//! Everything here is a linear, frequency-domain model evaluated at `s = jω`; the road,
//! the spectra and the indices live in `hiirs-spectra`. Where the paper is ambiguous the
//! project's model specification (`docs/model.md`) decides; each item cites the section it implements.
//!
//! ```
//! use hiirs_model::{HalfCar, Suspension, VehicleParams, HiirsParams};
//! let car = HalfCar::new(VehicleParams::default(), Suspension::Hiirs(HiirsParams::default())).unwrap();
//! let response = car.frequency_response(2.0 * std::f64::consts::PI * 1.5).unwrap();
//! assert!(response.displacement[2][0].norm() > 0.0);
//! ```

// Index loops mirror the matrix notation of the equations they implement.
#![warn(missing_docs)]
#![allow(clippy::needless_range_loop)]

pub mod complex2;
pub mod cornering;
pub mod equivalent;
pub mod error;
pub mod gaussian;
pub mod halfcar;
pub mod hydraulic;
pub mod params;
pub mod passive;
pub mod riccati;
pub mod state_space;

pub use cornering::{
    CorneringParams, StepSteerHistory, StepSteerIndices, GRADIENT_LEVELS_G, STANDARD_GRAVITY,
};
pub use equivalent::{CircuitParams, EquivalentStrut, HiirsModel, OperatingPoint, StrutStatistics};
pub use error::{approximate, echo_number, ModelError};
pub use halfcar::{FrequencyResponse, HalfCar, LateralResponse, ModalResponse, SolverPath};
pub use hydraulic::{HydraulicChain, SharedElements, StrutResponse};
pub use params::{
    AntiRollBarParams, BarGeometry, HiirsParams, SideParams, Suspension, SuspensionKind,
    TraditionalParams, UnknownSuspension, VehicleParams,
};
pub use passive::{
    InerterDamper, MaxwellBranch, PassiveFamily, PassiveNetwork, PassiveStrut, MAX_MAXWELL_BRANCHES,
};

/// Complex numbers used throughout (`f64` parts).
pub type C64 = num_complex::Complex64;
