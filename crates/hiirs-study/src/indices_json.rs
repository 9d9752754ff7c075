//! The indices as every output writes them: the documented names, without the quadrature's
//! bookkeeping (`evaluations`). Use with `#[serde(with = "hiirs_study::indices_json")]`.

use hiirs_spectra::Indices;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Serialize, Deserialize)]
struct Documented {
    ride_comfort: f64,
    road_holding: f64,
    road_holding_right: f64,
    harvested_power: f64,
    harvested_power_separate: f64,
    bounce_acceleration: f64,
    roll_acceleration: f64,
    bounce_acceleration_unweighted: f64,
    roll_acceleration_unweighted: f64,
    motor_flow_rms: [f64; 2],
    motor_flow_correlation: f64,
    strut_dissipated_power: f64,
    #[serde(default)]
    chamber_pressure_rms: [f64; 4],
    #[serde(default)]
    pressure_margin: f64,
}

/// Writes the documented fields.
pub fn serialize<S: Serializer>(i: &Indices, s: S) -> Result<S::Ok, S::Error> {
    Documented {
        ride_comfort: i.ride_comfort,
        road_holding: i.road_holding,
        road_holding_right: i.road_holding_right,
        harvested_power: i.harvested_power,
        harvested_power_separate: i.harvested_power_separate,
        bounce_acceleration: i.bounce_acceleration,
        roll_acceleration: i.roll_acceleration,
        bounce_acceleration_unweighted: i.bounce_acceleration_unweighted,
        roll_acceleration_unweighted: i.roll_acceleration_unweighted,
        motor_flow_rms: i.motor_flow_rms,
        motor_flow_correlation: i.motor_flow_correlation,
        strut_dissipated_power: i.strut_dissipated_power,
        chamber_pressure_rms: i.chamber_pressure_rms,
        pressure_margin: i.pressure_margin,
    }
    .serialize(s)
}

/// Reads the documented fields (the evaluation count is 0).
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Indices, D::Error> {
    let v = Documented::deserialize(d)?;
    Ok(Indices {
        ride_comfort: v.ride_comfort,
        road_holding: v.road_holding,
        road_holding_right: v.road_holding_right,
        harvested_power: v.harvested_power,
        harvested_power_separate: v.harvested_power_separate,
        bounce_acceleration: v.bounce_acceleration,
        roll_acceleration: v.roll_acceleration,
        bounce_acceleration_unweighted: v.bounce_acceleration_unweighted,
        roll_acceleration_unweighted: v.roll_acceleration_unweighted,
        motor_flow_rms: v.motor_flow_rms,
        motor_flow_correlation: v.motor_flow_correlation,
        strut_dissipated_power: v.strut_dissipated_power,
        chamber_pressure_rms: v.chamber_pressure_rms,
        pressure_margin: v.pressure_margin,
        evaluations: 0,
    })
}

/// The indices as a JSON value with the documented names.
pub fn to_value(i: &Indices) -> serde_json::Value {
    serialize(i, serde_json::value::Serializer).expect("numbers serialise")
}
