//! The two FMUs' variables as data: the parameters are config keys (name, unit and meaning
//! from the key table of hiirs-config, the start value from the configuration the FMU is
//! written with), the inputs and outputs are listed here. The value reference of a variable
//! is its index in its model's list, so that the binary and the modelDescription.xml written
//! from the same table cannot disagree.

use std::sync::OnceLock;

use hiirs_config::Config;
use hiirs_config::{keys, KeySpec};

/// The two models of the one binary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// The hydraulic system alone, its two struts moved by the host.
    Struts,
    /// The roll-plane half-car of `hiirs simulate` on a road given by the host.
    HalfCar,
}

impl Model {
    /// Both models.
    pub const ALL: [Model; 2] = [Model::Struts, Model::HalfCar];

    /// The model's name (and the .fmu file's stem).
    pub fn name(self) -> &'static str {
        match self {
            Model::Struts => "hiirs-struts",
            Model::HalfCar => "hiirs-halfcar",
        }
    }

    /// The FMI model identifier: the binary's file stem, a C identifier.
    pub fn identifier(self) -> &'static str {
        match self {
            Model::Struts => "hiirs_struts",
            Model::HalfCar => "hiirs_halfcar",
        }
    }

    /// One sentence on what the model is.
    pub fn description(self) -> &'static str {
        match self {
            Model::Struts => {
                "The nonlinear HIIRS hydraulics (cylinders, check-valve rectifiers, \
                 accumulators, pipes, the shared motor-generator) with both struts moved by the \
                 host: strut forces, pressures, motor speed and harvested power out"
            }
            Model::HalfCar => {
                "The nonlinear roll-plane half-car with the HIIRS of hiirs simulate, on the two \
                 road tracks given by the host: body and wheel motions, tire loads, pressures \
                 and harvested power out"
            }
        }
    }

    /// The model's variables, value reference = index.
    pub fn variables(self) -> &'static [Variable] {
        static STRUTS: OnceLock<Vec<Variable>> = OnceLock::new();
        static HALF_CAR: OnceLock<Vec<Variable>> = OnceLock::new();
        match self {
            Model::Struts => STRUTS.get_or_init(|| variables_of(Model::Struts)),
            Model::HalfCar => HALF_CAR.get_or_init(|| variables_of(Model::HalfCar)),
        }
    }

    /// The model's GUID: a hash of its name, the crate's version and every variable, so that
    /// a modelDescription.xml and a binary from different tables refuse each other.
    pub fn guid(self) -> &'static str {
        static GUIDS: OnceLock<[String; 2]> = OnceLock::new();
        let guids = GUIDS.get_or_init(|| Model::ALL.map(guid_of));
        &guids[self as usize]
    }

    /// The model whose GUID this is.
    pub fn from_guid(guid: &str) -> Option<Model> {
        Model::ALL.into_iter().find(|m| m.guid() == guid)
    }
}

/// What a variable is to the host.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// A fixed parameter: set before the initialisation ends.
    Parameter,
    /// A continuous input, set at every communication point.
    Input,
    /// A continuous output.
    Output,
}

impl Causality {
    /// The FMI attribute value.
    pub fn fmi_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// What the host moves: `[left, right]` positions, then their velocities, then (the struts)
/// the generator's load, then (the half-car) the lateral acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input {
    /// Position of side `j`: strut compression (struts) or road elevation (half-car), m.
    Position(usize),
    /// Velocity of side `j`, m/s.
    Velocity(usize),
    /// The generator's external load resistance, Ω (struts).
    LoadResistance,
    /// The car's lateral acceleration, m/s² (half-car; docs/model.md §11).
    LateralAcceleration,
}

impl Input {
    /// Index in the input vector.
    pub fn index(self) -> usize {
        match self {
            Input::Position(j) => j,
            Input::Velocity(j) => 2 + j,
            Input::LoadResistance => 4,
            Input::LateralAcceleration => 5,
        }
    }
}

/// What a model reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// Strut force resisting compression, N.
    StrutForce(usize),
    /// Strut compression, m.
    Compression(usize),
    /// Absolute chamber pressure `[left 1, left 2, right 1, right 2]`, Pa.
    ChamberPressure(usize),
    /// Absolute HP (0) and LP (1) manifold pressure, Pa.
    ManifoldPressure(usize),
    /// Rotor speed, rad/s.
    MotorSpeed,
    /// Generator current, A.
    Current,
    /// Electrical power into the external load `I²R`, W.
    HarvestedPower,
    /// Body bounce, m.
    Bounce,
    /// Body roll, rad.
    Roll,
    /// Body bounce velocity, m/s.
    BounceVelocity,
    /// Body roll rate, rad/s.
    RollVelocity,
    /// Body bounce acceleration, m/s².
    BounceAcceleration,
    /// Body roll acceleration, rad/s².
    RollAcceleration,
    /// Wheel displacement of side `j`, m.
    Wheel(usize),
    /// Wheel velocity of side `j`, m/s.
    WheelVelocity(usize),
    /// Dynamic tire load of side `j` (Eq. 22), N.
    TireLoad(usize),
}

/// What a variable stands for.
#[derive(Debug, Clone, Copy)]
pub enum Role {
    /// A config key.
    Key(&'static KeySpec),
    /// An input.
    Input(Input),
    /// An output.
    Output(Output),
}

/// One scalar variable of a model (all are Real).
#[derive(Debug, Clone)]
pub struct Variable {
    /// The name (a config key for the parameters).
    pub name: String,
    /// SI unit ("" for none).
    pub unit: &'static str,
    /// Meaning.
    pub description: String,
    /// Parameter, input or output.
    pub causality: Causality,
    /// What it stands for.
    pub role: Role,
}

impl Variable {
    /// The start value under `config`: a key's value, the load's `hiirs.external_resistance`,
    /// 0 for the moving inputs; none for the outputs (calculated).
    pub fn start(&self, config: &Config) -> Option<f64> {
        match self.role {
            Role::Key(spec) => Some((spec.get)(config)),
            Role::Input(Input::LoadResistance) => Some(config.hiirs.external_resistance),
            Role::Input(_) => Some(0.0),
            Role::Output(_) => None,
        }
    }
}

const SIDES: [&str; 2] = ["left", "right"];

/// The config keys that are a model's parameters: the HIIRS's and the simulation's (the
/// struts without `hiirs.external_resistance`, which is their load input), and for the
/// half-car the car's, each side by its own key.
pub fn parameter_keys(model: Model) -> impl Iterator<Item = &'static KeySpec> {
    keys().iter().filter(move |spec| {
        let key = spec.key;
        let hydraulic = key.starts_with("hiirs.") || key.starts_with("simulation.");
        match model {
            Model::Struts => hydraulic && key != "hiirs.external_resistance",
            Model::HalfCar => hydraulic || is_car_key(key),
        }
    })
}

/// A key of the car's own: the sprung mass and inertia and each side's key (the both-sides
/// keys that set the two at once are left out, so that no two parameters write one value).
fn is_car_key(key: &str) -> bool {
    let Some(field) = key.strip_prefix("vehicle.") else {
        return false;
    };
    let per_side = format!("vehicle.left.{field}");
    field.contains('.') || !keys().iter().any(|s| s.key == per_side)
}

fn input(name: String, unit: &'static str, description: String, which: Input) -> Variable {
    Variable {
        name,
        unit,
        description,
        causality: Causality::Input,
        role: Role::Input(which),
    }
}

fn output(name: &str, unit: &'static str, description: &str, which: Output) -> Variable {
    Variable {
        name: name.into(),
        unit,
        description: description.into(),
        causality: Causality::Output,
        role: Role::Output(which),
    }
}

fn variables_of(model: Model) -> Vec<Variable> {
    let mut v: Vec<Variable> = parameter_keys(model)
        .map(|spec| Variable {
            name: spec.key.into(),
            unit: spec.unit,
            description: spec.meaning.into(),
            causality: Causality::Parameter,
            role: Role::Key(spec),
        })
        .collect();
    let (position, what) = match model {
        Model::Struts => ("compression", "strut compression"),
        Model::HalfCar => ("road", "road elevation under the tire"),
    };
    for (j, side) in SIDES.iter().enumerate() {
        let name = format!("{position}_{side}");
        let text = format!("{what}, {side} side (from static equilibrium)");
        v.push(input(name, "m", text, Input::Position(j)));
    }
    for (j, side) in SIDES.iter().enumerate() {
        let name = format!("{position}_velocity_{side}");
        let text = format!("rate of the {what}, {side} side");
        v.push(input(name, "m/s", text, Input::Velocity(j)));
    }
    if model == Model::Struts {
        let text = "external load resistance R of the generator (the host may control it; \
                    start: hiirs.external_resistance)";
        v.push(input(
            "load_resistance".into(),
            "Ω",
            text.into(),
            Input::LoadResistance,
        ));
    }
    if model == Model::HalfCar {
        let text = "lateral acceleration of the car, positive towards the right (the body \
                    rolls towards the left, docs/model.md §11); held over each communication \
                    step";
        v.push(input(
            "lateral_acceleration".into(),
            "m/s2",
            text.into(),
            Input::LateralAcceleration,
        ));
        v.extend(car_outputs());
    }
    v.extend(hydraulic_outputs());
    v
}

fn car_outputs() -> Vec<Variable> {
    let mut v = vec![
        output("bounce", "m", "body bounce", Output::Bounce),
        output("roll", "rad", "body roll angle", Output::Roll),
        output(
            "bounce_velocity",
            "m/s",
            "body bounce velocity",
            Output::BounceVelocity,
        ),
        output(
            "roll_velocity",
            "rad/s",
            "body roll rate",
            Output::RollVelocity,
        ),
        output(
            "bounce_acceleration",
            "m/s2",
            "body bounce acceleration",
            Output::BounceAcceleration,
        ),
        output(
            "roll_acceleration",
            "rad/s2",
            "body roll acceleration",
            Output::RollAcceleration,
        ),
    ];
    for (j, side) in SIDES.iter().enumerate() {
        v.push(output(
            &format!("wheel_{side}"),
            "m",
            &format!("wheel displacement, {side}"),
            Output::Wheel(j),
        ));
        v.push(output(
            &format!("wheel_velocity_{side}"),
            "m/s",
            &format!("wheel velocity, {side}"),
            Output::WheelVelocity(j),
        ));
        v.push(output(
            &format!("tire_load_{side}"),
            "N",
            &format!("dynamic tire load k_t(y_w - road) + c_t(dy_w - droad) (Eq. 22), {side}"),
            Output::TireLoad(j),
        ));
        v.push(output(
            &format!("compression_{side}"),
            "m",
            &format!("strut compression, {side}"),
            Output::Compression(j),
        ));
    }
    v
}

fn hydraulic_outputs() -> Vec<Variable> {
    let mut v = Vec::new();
    for (j, side) in SIDES.iter().enumerate() {
        v.push(output(
            &format!("strut_force_{side}"),
            "N",
            &format!("strut force resisting compression A1 p1 - A2 p2, {side}"),
            Output::StrutForce(j),
        ));
    }
    for (j, side) in SIDES.iter().enumerate() {
        for chamber in [1, 2] {
            v.push(output(
                &format!("p_chamber{chamber}_{side}"),
                "Pa",
                &format!("absolute pressure of chamber {chamber}, {side} strut"),
                Output::ChamberPressure(2 * j + chamber - 1),
            ));
        }
    }
    v.push(output(
        "p_hp",
        "Pa",
        "absolute pressure of the high-pressure manifold",
        Output::ManifoldPressure(0),
    ));
    v.push(output(
        "p_lp",
        "Pa",
        "absolute pressure of the low-pressure manifold",
        Output::ManifoldPressure(1),
    ));
    v.push(output(
        "motor_speed",
        "rad/s",
        "rotor speed of the motor-generator",
        Output::MotorSpeed,
    ));
    v.push(output("current", "A", "generator current", Output::Current));
    v.push(output(
        "harvested_power",
        "W",
        "electrical power into the external load I^2 R",
        Output::HarvestedPower,
    ));
    v
}

/// FNV-1a, 64 bits, from `seed`.
fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(seed, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn guid_of(model: Model) -> String {
    let mut text = format!("{}|{}", model.name(), env!("CARGO_PKG_VERSION"));
    for v in model.variables() {
        text.push_str(&format!(
            "|{}:{}:{}",
            v.name,
            v.causality.fmi_name(),
            v.unit
        ));
    }
    let a = fnv1a(0xcbf2_9ce4_8422_2325, text.as_bytes());
    let b = fnv1a(a ^ 0x9e37_79b9_7f4a_7c15, text.as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The variable of `model` with value reference `vr`.
pub fn variable(model: Model, vr: u32) -> Option<&'static Variable> {
    model.variables().get(vr as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every parameter is a distinct config key; the GUIDs differ; each model has its
    /// inputs and the outputs the brief lists.
    #[test]
    fn tables_hold_the_keys_inputs_and_outputs() {
        for model in Model::ALL {
            let vars = model.variables();
            let mut names: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), vars.len(), "{model:?}: unique names");
            assert!(names.contains(&"simulation.cracking_pressure"));
            assert!(names.contains(&"hiirs.cylinder_bore"));
            assert!(names.contains(&"strut_force_left") && names.contains(&"harvested_power"));
            assert_eq!(Model::from_guid(model.guid()), Some(model));
        }
        assert_ne!(Model::Struts.guid(), Model::HalfCar.guid());
        let car: Vec<&str> = Model::HalfCar
            .variables()
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        assert!(
            car.contains(&"vehicle.left.tire_stiffness")
                && !car.contains(&"vehicle.tire_stiffness")
        );
        assert!(car.contains(&"vehicle.sprung_mass") && car.contains(&"road_velocity_right"));
        let struts: Vec<&str> = Model::Struts
            .variables()
            .iter()
            .map(|v| v.name.as_str())
            .collect();
        assert!(
            struts.contains(&"load_resistance") && !struts.contains(&"hiirs.external_resistance")
        );
        assert!(!struts.iter().any(|n| n.starts_with("vehicle.")));
    }
}
