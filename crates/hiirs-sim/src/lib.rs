//! The nonlinear time-domain half-car of the HIIRS project (`docs/nonlinear.md`): the same
//! mechanics as the linear model (docs/model.md §1) with the HIIRS as a lumped hydraulic network
//! — liquid with entrained air whose pressure is floored at the vapour pressure (cavitation),
//! chamber compressibility with stroke-dependent volumes, lumped pipes, two rectifier
//! bridges of check valves with a cracking pressure, gas accumulators with a polytropic law
//! and one shared motor–generator — driven by a synthesised two-track road (docs/model.md §2) or
//! deterministic inputs or a lateral acceleration in a corner (docs/model.md §11), integrated by an explicit Runge–Kutta pair held inside its
//! stability region, and by diffsol's adaptive variable-order BDF where that proves stiff
//! ([`integrate`]), with an energy balance, and the indices of docs/model.md §3 computed from the
//! simulated records.
//!
//! ```
//! use hiirs_model::{Suspension, TraditionalParams, VehicleParams};
//! use hiirs_sim::{simulate, InputSpec, Scenario};
//! let mut s = Scenario::new(VehicleParams::default(),
//!     Suspension::Traditional(TraditionalParams::default()), InputSpec::Road);
//! s.duration = 4.0;
//! s.nonlinear.warmup = 1.0;
//! let r = simulate(&s, None).unwrap();
//! assert!(r.indices.ride_comfort > 0.3 && r.energy.relative_residual.abs() < 0.01);
//! ```
#![warn(missing_docs)]

// Always built: the `[simulation]` parameters, the fluid law and the error type, which
// hiirs-config needs. The model, the integrator and what runs it need the `integrator`
// feature (diffsol), on by default and enabled by every crate that simulates.
pub mod control;
pub mod error;
pub mod fluid;
pub mod params;

#[cfg(feature = "integrator")]
pub mod budget;
#[cfg(feature = "integrator")]
pub mod compare;
#[cfg(feature = "integrator")]
pub mod cornering;
#[cfg(feature = "integrator")]
mod gas;
#[cfg(feature = "integrator")]
pub mod integrate;
#[cfg(feature = "integrator")]
pub mod jacobian;
#[cfg(feature = "integrator")]
pub mod model;
#[cfg(feature = "integrator")]
pub mod record;
#[cfg(feature = "integrator")]
pub mod simulate;

#[cfg(feature = "integrator")]
pub use compare::{
    compare, compare_one, record_resolution, road_period, CompareOptions, Comparison, Figures,
    KindComparison,
};
pub use control::ControlParams;
#[cfg(feature = "integrator")]
pub use control::{simulate_controlled, Controller};
#[cfg(feature = "integrator")]
pub use cornering::{roll_gradient, roll_gradients, RollGradient};
pub use error::SimError;
pub use fluid::{Fluid, FluidParams};
#[cfg(feature = "integrator")]
pub use model::{Excitation, LateralAcceleration, LateralLoad, System};
pub use params::NonlinearParams;
#[cfg(feature = "integrator")]
pub use simulate::{
    cavitation_share, indices_of, rig_impedance, setup, simulate, EnergyBalance, InputSpec, Record,
    Scenario, Setup, SimIndices, SimResult, Weighting,
};
