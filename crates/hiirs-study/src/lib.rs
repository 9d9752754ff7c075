//! Studies built on the hiirs model, spectra and optimiser. [`passive_limit`]: the best ride
//! comfort any passive linear strut network could give the car at a given road holding, and
//! where a design sits against it (issue 16).

pub mod passive_limit;
