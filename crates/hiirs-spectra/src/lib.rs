//! The two-track random road, the response spectra of the half-car on it, and the three
//! performance indices of Guo et al. (2023): the ISO 2631 weighted ride comfort `J1`
//! (Eq. 21), the dynamic tire load `J2` (Eq. 24) and the harvested power `J3` (Eqs. 25–27,
//! docs/model.md §5).
//!
//! ```
//! use hiirs_model::{HalfCar, Suspension, TraditionalParams, VehicleParams};
//! use hiirs_spectra::{Evaluator, RoadParams, Band};
//! let evaluator = Evaluator::new(RoadParams::default(), Band::default(), 1e-5).unwrap();
//! let car = HalfCar::new(VehicleParams::default(), Suspension::Traditional(TraditionalParams::default())).unwrap();
//! let indices = evaluator.evaluate(&car).unwrap();
//! assert!(indices.ride_comfort > 0.5 && indices.ride_comfort < 2.0);
//! ```

// Index loops mirror the matrix notation of the equations they implement.
#![warn(missing_docs)]
#![allow(clippy::needless_range_loop)]

pub mod active;
pub mod cornering;
pub mod equivalent;
pub mod error;
pub mod evaluate;
pub mod index_fields;
pub mod quadrature;
pub mod rational_fit;
pub mod record;
pub mod road;
pub mod spectra;
pub mod synthesis;
pub mod weighting;

pub use cornering::{sine_steer, step_steer, SineSteer, SineSteerGrid, StepSteer};
pub use equivalent::EquivalentEvaluation;
pub use error::SpectraError;
pub use evaluate::{Evaluator, Indices};
pub use index_fields::{index_field, FieldShape, IndexField, INDEX_FIELDS};
pub use record::RecordResolution;
pub use road::{Band, RoadClass, RoadParams, RoadSpectrum};
pub use spectra::{response_spectra, ResponseSpectra};
