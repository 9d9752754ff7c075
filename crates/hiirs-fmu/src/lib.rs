//! The nonlinear HIIRS of hiirs-sim as two FMI 2.0 co-simulation FMUs (Functional Mock-up
//! Interface, Modelica Association), so that a vehicle engineer's own simulator (any FMI
//! importer) can drive it (`docs/fmu.md`):
//! * **`hiirs-struts`**: the hydraulic system alone (cylinders, rectifiers, accumulators,
//!   pipes, the shared motor–generator); inputs each strut's compression and its rate and the
//!   generator's load resistance; outputs the strut forces, the four chamber pressures, the
//!   manifold pressures, the motor speed, current and harvested power;
//! * **`hiirs-halfcar`**: the roll-plane half-car of `hiirs simulate`; inputs the two road
//!   tracks and their rates; outputs the body and wheel motions, tire loads, strut forces,
//!   pressures and power.
//!
//! The parameters of both are the configuration keys (`hiirs.*`, `simulation.*`, and the
//! car's `vehicle.*` for the half-car) with the unit and meaning of hiirs-config's key table.
//!
//! The crate is both the binary inside the FMUs (`cdylib`: the C API, [`capi`], over one
//! instance's simulation, [`slave`], under the standard's state machine, [`machine`]) and the
//! library that writes them (`rlib`: the variables as data, [`variables`]; the
//! `modelDescription.xml`, [`description`]; the zip, [`package`]). The writer lives here
//! rather than in hiirs-report because the binary and the description must come from one
//! variable table (the value references are indices into it and the GUID is its hash):
//! kept in one crate they cannot drift apart, and both front ends (`hiirs fmu`,
//! `hiirs.fmu.export`) call the same [`package::write_fmu`]. One binary serves both models
//! (`fmi2Instantiate` tells them apart by the GUID), copied into each FMU under its model
//! identifier.
#![warn(missing_docs)]

pub mod capi;
pub mod description;
pub mod machine;
pub mod package;
pub mod slave;
pub mod variables;

pub use package::{find_binary, read_binary, write_fmu, PackageError};
pub use variables::Model;
