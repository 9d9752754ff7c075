//! The hiirs configuration: one flat set of dotted keys (`vehicle.*`, `road.*`,
//! `traditional.*`, `anti_roll_bar.*`, `hiirs.*`, `integration.*`), every one optional and
//! defaulting to the value in docs/model.md, read from TOML and overridden by `key=value` strings.
//!
//! Every failure is a [`ConfigError`] whose message is one line naming the key, row or file
//! and what was expected.
//!
//! ```
//! use hiirs_config::Config;
//! let mut config = Config::from_toml_str("[hiirs]\ncylinder_bore = 0.04\n", "example.toml").unwrap();
//! config.apply_override("road.class=D").unwrap();
//! assert_eq!(config.get("hiirs.cylinder_bore").unwrap(), 0.04);
//! assert!(config.apply_override("hiirs.cylinder_bor=0.04").unwrap_err().to_string().contains("hiirs.cylinder_bore"));
//! ```
#![warn(missing_docs)]

mod config;
mod error;
mod keys;

pub use config::{flatten_toml, Config, ParamValue, MAX_CONFIG_BYTES};
pub use error::{escape_controls, one_line, shorten, ConfigError};
pub use hiirs_model::echo_number;
pub use keys::{
    config_toml, default_toml, format_value, key_spec, keys, nearest, suggest, values_toml,
    KeySpec, ARB_GEOMETRY_KEY, MODEL_KEY, ROAD_CLASS_KEY,
};
