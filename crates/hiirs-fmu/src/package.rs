//! Writing an `.fmu`: the zip of `modelDescription.xml`, the binary as
//! `binaries/linux64/<modelIdentifier>.so`, the configuration whose values are the start
//! values (`resources/config.toml`, read by the binary at `fmi2Instantiate`) and a page of
//! documentation; and finding the binary that goes into it.

use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use hiirs_config::keys;
use hiirs_config::Config;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use crate::description::{model_description, xml_escape};
use crate::variables::Model;

/// The configuration's file in the FMU's resources.
pub const CONFIG_FILE: &str = "config.toml";

/// The platform folder of the binary this build makes (FMI 2.0 §2.4: `linux64`).
pub const PLATFORM: &str = "linux64";

/// The file name cargo gives the shared library of this crate.
pub const BINARY_NAME: &str = "libhiirs_fmu.so";

/// The environment variable that names the binary, where it is not beside the executable.
pub const BINARY_VARIABLE: &str = "HIIRS_FMU_BINARY";

/// Why an FMU could not be written.
#[derive(Debug)]
pub enum PackageError {
    /// The binary is not where it was looked for (a build or install step is missing).
    MissingBinary(String),
    /// The place given is not one to write to, or the binary named is not a file (bad input).
    Input(String),
    /// Writing failed.
    Io(String),
}

impl std::fmt::Display for PackageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PackageError::MissingBinary(t) | PackageError::Input(t) | PackageError::Io(t) => {
                f.write_str(t)
            }
        }
    }
}

impl std::error::Error for PackageError {}

/// Every numeric key of `config` as flat TOML (`key = value`, each side's keys after the
/// shared ones), exact to the last bit: what the binary reads back as its start values.
pub fn config_text(config: &Config) -> String {
    let mut out =
        String::from("# The start values of this FMU's parameters (hiirs configuration keys).\n");
    for spec in keys() {
        out.push_str(&format!("{} = {:?}\n", spec.key, (spec.get)(config)));
    }
    out
}

fn documentation(model: Model) -> String {
    let mut rows = String::new();
    for v in model.variables() {
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            xml_escape(&v.name),
            v.causality.fmi_name(),
            xml_escape(v.unit),
            xml_escape(&v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head><body>\n\
         <h1>{name}</h1>\n<p>{what}.</p>\n<p>Between communication points each input is \
         extrapolated linearly: with the derivative the host sets \
         (fmi2SetRealInputDerivatives), else a position moves with its velocity input and a \
         velocity is held. The parameters are the hiirs configuration keys (docs/model.md, \
         docs/nonlinear.md); the integrator is that of hiirs simulate.</p>\n\
         <table><tr><th>variable</th><th>causality</th><th>unit</th><th>meaning</th></tr>\n\
         {rows}</table>\n</body></html>\n",
        name = model.name(),
        what = xml_escape(model.description()),
    )
}

/// The bytes of the `.fmu` of `model` with `config`'s start values and `binary`.
pub fn fmu_bytes(model: Model, config: &Config, binary: &[u8]) -> Result<Vec<u8>, PackageError> {
    let io = |e: &dyn std::fmt::Display| PackageError::Io(format!("zip of {}: {e}", model.name()));
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let deflated = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let entries: [(String, Vec<u8>); 4] = [
        (
            "modelDescription.xml".into(),
            model_description(model, config).into_bytes(),
        ),
        (
            format!("binaries/{PLATFORM}/{}.so", model.identifier()),
            binary.to_vec(),
        ),
        (
            format!("resources/{CONFIG_FILE}"),
            config_text(config).into_bytes(),
        ),
        (
            "documentation/index.html".into(),
            documentation(model).into_bytes(),
        ),
    ];
    for (name, bytes) in &entries {
        zip.start_file(name.as_str(), deflated)
            .map_err(|e| io(&e))?;
        zip.write_all(bytes).map_err(|e| io(&e))?;
    }
    Ok(zip.finish().map_err(|e| io(&e))?.into_inner())
}

/// Writes the `.fmu` of `model` to `path` (through `hiirs_files::atomic_write`).
pub fn write_fmu(
    path: &Path,
    model: Model,
    config: &Config,
    binary: &[u8],
) -> Result<(), PackageError> {
    let bytes = fmu_bytes(model, config, binary)?;
    hiirs_files::atomic_write(path, &bytes).map_err(|e| {
        if e.is_input() {
            PackageError::Input(e.to_string())
        } else {
            PackageError::Io(e.to_string())
        }
    })
}

/// Where the binary is: the file `HIIRS_FMU_BINARY` names, else `libhiirs_fmu.so` in
/// `beside` (the folder of the executable: cargo builds both into one target folder).
pub fn find_binary(beside: Option<&Path>) -> Result<PathBuf, PackageError> {
    if let Some(named) = std::env::var_os(BINARY_VARIABLE) {
        let path = PathBuf::from(named);
        return if path.is_file() {
            Ok(path)
        } else {
            Err(PackageError::Input(format!(
                "{BINARY_VARIABLE}={}: not a file (expected the FMU binary {BINARY_NAME})",
                path.display()
            )))
        };
    }
    let dir = beside.ok_or_else(|| {
        PackageError::MissingBinary(format!(
            "the FMU binary {BINARY_NAME}: set {BINARY_VARIABLE} to its path"
        ))
    })?;
    let path = dir.join(BINARY_NAME);
    if path.is_file() {
        Ok(path)
    } else {
        Err(PackageError::MissingBinary(format!(
            "the FMU binary {BINARY_NAME} is not in {} (build it with `cargo build --release \
             -p hiirs-fmu`, or set {BINARY_VARIABLE} to its path)",
            dir.display()
        )))
    }
}

/// Largest binary read, bytes (256 MiB: a shared library of this crate is some megabytes).
pub const MAX_BINARY_BYTES: u64 = 256 << 20;

/// Reads the binary at `path`, checking that it is a regular file of a plausible size first.
pub fn read_binary(path: &Path) -> Result<Vec<u8>, PackageError> {
    let shown = path.display();
    let meta = std::fs::metadata(path)
        .map_err(|e| PackageError::MissingBinary(format!("the FMU binary {shown}: {e}")))?;
    if !meta.is_file() {
        return Err(PackageError::Input(format!(
            "the FMU binary {shown}: not a regular file"
        )));
    }
    if meta.len() > MAX_BINARY_BYTES {
        return Err(PackageError::Input(format!(
            "the FMU binary {shown}: {} bytes, more than a shared library of hiirs-fmu ({MAX_BINARY_BYTES})",
            meta.len()
        )));
    }
    std::fs::read(path)
        .map_err(|e| PackageError::Io(format!("reading the FMU binary {shown}: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The configuration written into the resources reads back as the same configuration,
    /// an asymmetric car included.
    #[test]
    fn resources_config_reads_back_exactly() {
        let mut config = Config::default();
        config
            .set_value("vehicle.left.tire_stiffness", 2.1e5)
            .unwrap();
        config.set_value("hiirs.pipe_length", 1.0 / 3.0).unwrap();
        config
            .set_value("simulation.cracking_pressure", 1.5e4)
            .unwrap();
        let back = Config::from_toml_str(&config_text(&config), "resources").unwrap();
        for spec in keys() {
            assert_eq!((spec.get)(&back), (spec.get)(&config), "{}", spec.key);
        }
    }
}
