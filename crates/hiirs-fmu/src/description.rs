//! `modelDescription.xml` (FMI 2.0, co-simulation) of a model, written from its variable
//! table ([`crate::variables`]) with the start values of a configuration.

use std::collections::BTreeSet;
use std::fmt::Write;

use hiirs_config::Config;

use crate::variables::{Causality, Model};

/// Text with the five XML special characters escaped, for an attribute value (control
/// characters become spaces: none is allowed in XML 1.0 attributes as written).
pub fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A real number as XML Schema's `xs:double` reads it back exactly.
fn double(v: f64) -> String {
    format!("{v:e}")
}

/// The modelDescription.xml of `model`, its parameters starting at `config`'s values.
pub fn model_description(model: Model, config: &Config) -> String {
    let vars = model.variables();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="hiirs {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        model.name(),
        model.guid(),
        xml_escape(model.description()),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#,
        model.identifier()
    );
    let units: BTreeSet<&str> = vars
        .iter()
        .map(|v| v.unit)
        .filter(|u| !u.is_empty())
        .collect();
    x.push_str("  <UnitDefinitions>\n");
    for unit in &units {
        let _ = writeln!(x, r#"    <Unit name="{}"/>"#, xml_escape(unit));
    }
    x.push_str("  </UnitDefinitions>\n");
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="0" stopTime="10" stepSize="{}"/>"#,
        double(1.0 / config.simulation.output_rate)
    );
    x.push_str("  <ModelVariables>\n");
    for (vr, v) in vars.iter().enumerate() {
        let _ = write!(
            x,
            r#"    <ScalarVariable name="{}" valueReference="{vr}" description="{}" causality="{}""#,
            xml_escape(&v.name),
            xml_escape(&v.description),
            v.causality.fmi_name()
        );
        let (variability, initial) = match v.causality {
            Causality::Parameter => ("fixed", Some("exact")),
            Causality::Input => ("continuous", None),
            Causality::Output => ("continuous", Some("calculated")),
        };
        let _ = write!(x, r#" variability="{variability}""#);
        if let Some(initial) = initial {
            let _ = write!(x, r#" initial="{initial}""#);
        }
        x.push_str(">\n      <Real");
        if !v.unit.is_empty() {
            let _ = write!(x, r#" unit="{}""#, xml_escape(v.unit));
        }
        if let Some(start) = v.start(config) {
            let _ = write!(x, r#" start="{}""#, double(start));
        }
        x.push_str("/>\n    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&k| vars[k].causality == Causality::Output)
        .collect();
    for k in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, k + 1);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for k in &outputs {
        let _ = writeln!(x, r#"      <Unknown index="{}"/>"#, k + 1);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The description names every variable once with its value reference, and the start
    /// values are the configuration's.
    #[test]
    fn description_lists_every_variable_with_the_configs_starts() {
        let mut config = Config::default();
        config.set_value("hiirs.cylinder_bore", 0.0437).unwrap();
        for model in Model::ALL {
            let xml = model_description(model, &config);
            assert_eq!(
                xml.matches("<ScalarVariable ").count(),
                model.variables().len()
            );
            assert!(xml.contains(model.guid()));
            assert!(xml.contains(r#"name="hiirs.cylinder_bore""#));
            assert!(xml.contains(r#"start="4.37e-2""#), "{model:?}");
            assert!(!xml.contains("start=\"NaN\"") && !xml.contains("inf"));
        }
        assert_eq!(xml_escape("a<b & \"c\"\n"), "a&lt;b &amp; &quot;c&quot; ");
    }
}
