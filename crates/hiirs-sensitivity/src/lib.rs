//! Global sensitivity analysis for any model `Fn(&[f64]) -> Vec<f64>` with several outputs.
//!
//! In the manner of SALib, every method is a `sample` step, which returns plain serialisable
//! data holding the points to evaluate, and an `analyze` step, which takes that sample and the
//! model outputs (one row per point, in point order). Points can therefore be evaluated
//! anywhere — with [`evaluate`] (parallel, order-preserving, with progress reports) or in a
//! separate batch run — and analysed later.
//!
//! * [`morris`]: elementary-effects screening (Morris 1991; Campolongo, Cariboni & Saltelli
//!   2007; Saltelli et al. 2008, *Global Sensitivity Analysis: The Primer*, ch. 3), with groups
//!   and optimised trajectories.
//! * [`sobol`]: first- and total-order Sobol' indices on a Saltelli design (Saltelli 2002;
//!   Saltelli et al. 2010; Jansen 1999) over an Owen-scrambled Sobol' sequence.
//!
//! Every random draw comes from a caller-supplied `u64` seed (ChaCha8), and results are
//! bit-identical whatever the number of rayon threads.
//!
//! ```
//! use hiirs_sensitivity::{evaluate, morris, sobol, BootstrapOptions, Parameter, ParameterSpace};
//!
//! let space = ParameterSpace::new(vec![
//!     Parameter::uniform("mass", 300.0, 500.0),
//!     Parameter::log("damping", 100.0, 10_000.0),
//! ])?;
//! let model = |x: &[f64]| Ok::<_, std::convert::Infallible>(vec![x[0] + x[1].ln(), x[0] * x[1]]);
//!
//! let design = morris::sample(&space, &morris::MorrisOptions::new(20, 42))?;
//! let outputs = evaluate(design.points(), model, None)?;
//! let screening = morris::analyze(&design, &outputs, &BootstrapOptions::with_seed(7))?;
//! println!("{:?}", screening.outputs[0].ranking());
//!
//! let design = sobol::sample(&space, &sobol::SobolOptions::new(1024, 42))?;
//! let outputs = evaluate(design.points(), model, None)?;
//! let indices = sobol::analyze(&design, &outputs, &BootstrapOptions::with_seed(7))?;
//! assert!(indices.outputs[0].total_order[0] > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod error;
mod evaluate;
pub mod morris;
pub mod sobol;
mod space;
mod stats;

pub use error::{EvaluationError, SensitivityError};
pub use evaluate::evaluate;
pub use space::{Factor, Parameter, ParameterSpace, Scale};
pub use stats::{normal_quantile, validate_outputs, BootstrapOptions};
