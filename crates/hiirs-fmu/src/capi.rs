//! The FMI 2.0 co-simulation C API over [`Slave`]: every function of `fmi2Functions.h` that a
//! co-simulation FMU exports, each checked against the state machine ([`crate::machine`]),
//! each body run under `catch_unwind` so that no panic crosses into the host, and each
//! failure logged through the host's logger with the instance's name. One binary serves both
//! models: `fmi2Instantiate` tells them apart by the GUID.

// The exported functions take the host's raw pointers, as the standard declares them; each
// checks them for null before reading.
#![allow(clippy::missing_safety_doc, non_snake_case)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use hiirs_config::Config;

use crate::machine::{Call, State};
use crate::slave::Slave;
use crate::variables::{variable, Model};

/// `fmi2Status`.
pub type Status = c_int;
/// `fmi2OK`.
pub const OK: Status = 0;
/// `fmi2Warning`.
pub const WARNING: Status = 1;
/// `fmi2Discard`.
pub const DISCARD: Status = 2;
/// `fmi2Error`.
pub const ERROR: Status = 3;
/// `fmi2Fatal`.
pub const FATAL: Status = 4;

/// `fmi2CoSimulation` of `fmi2Type`.
pub const CO_SIMULATION: c_int = 1;

/// `fmi2CallbackLogger`: (environment, instance name, status, category, format, ...).
pub type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct CallbackFunctions {
    /// The host's logger.
    pub logger: Option<Logger>,
    /// The host's allocator (unused: the FMU uses Rust's own).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// The host's deallocator (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// For asynchronous steps (unused: every step completes before `fmi2DoStep` returns).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    /// Handed back to the logger.
    pub component_environment: *mut c_void,
}

/// One FMU instance.
pub struct Instance {
    name: CString,
    callbacks: CallbackFunctions,
    debug_logging: bool,
    state: State,
    /// The start values (the FMU's resources), for `fmi2Reset`.
    start: Config,
    slave: Slave,
}

impl Instance {
    /// Sends `message` to the host's logger (errors and warnings always; the rest with
    /// debug logging on).
    fn log(&self, status: Status, message: &str) {
        if status == OK && !self.debug_logging {
            return;
        }
        log_to(&self.callbacks, &self.name, status, message);
    }
}

fn category(status: Status) -> &'static CStr {
    match status {
        OK => c"logAll",
        WARNING => c"logStatusWarning",
        DISCARD => c"logStatusDiscard",
        ERROR => c"logStatusError",
        _ => c"logStatusFatal",
    }
}

/// Calls the host's logger with `message` as the format, its `%` doubled: a host that
/// expands the format (as the standard has it) shows the message as written, and one that
/// shows the format as it comes (FMPy) shows it whole too.
fn log_to(callbacks: &CallbackFunctions, name: &CStr, status: Status, message: &str) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let text = CString::new(message.replace('\0', " ").replace('%', "%%")).expect("no NUL left");
    // SAFETY: the logger is the host's, called with NUL-terminated strings that outlive it.
    unsafe {
        logger(
            callbacks.component_environment,
            name.as_ptr(),
            status,
            category(status).as_ptr(),
            text.as_ptr(),
        );
    }
}

/// The text of a panic's payload.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `body` on the instance behind `c` if `call` is admitted in its state, moving it as
/// the call leads on success and to the error state when `body` fails or panics (an
/// out-of-order call is refused and leaves the state as it was).
unsafe fn with_instance(
    c: *mut c_void,
    call: Call,
    body: impl FnOnce(&mut Instance) -> Result<(), String>,
) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is one fmi2Instantiate returned and not yet freed.
    let instance = unsafe { &mut *(c as *mut Instance) };
    if let Err(text) = instance.state.admit(call) {
        instance.log(ERROR, &text);
        return ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| body(instance))) {
        Ok(Ok(())) => {
            instance.state = call.leads_to(instance.state);
            OK
        }
        Ok(Err(text)) => {
            instance.log(ERROR, &format!("{}: {text}", call.name()));
            if !matches!(call, Call::Set | Call::Get | Call::GetStatus) {
                instance.state = State::Error;
            }
            ERROR
        }
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            instance.log(ERROR, &format!("{}: internal error: {text}", call.name()));
            instance.state = State::Error;
            ERROR
        }
    }
}

/// The path of a `file:` URI (`file:///a/b`, `file:/a/b`, `file://localhost/a/b`), with
/// its percent escapes decoded.
pub fn path_of_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let rest = match rest.strip_prefix("//") {
        Some(after) => &after[after.find('/')?..],
        None => rest,
    };
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

/// The configuration in the FMU's resources (`resources/config.toml`): its start values.
fn resource_config(location: *const c_char) -> Result<Config, String> {
    if location.is_null() {
        return Err("no resource location: the start values are in resources/config.toml".into());
    }
    // SAFETY: a non-null fmi2String is a NUL-terminated string of the host's.
    let uri = unsafe { CStr::from_ptr(location) }.to_string_lossy();
    let dir = path_of_uri(&uri).ok_or_else(|| {
        format!(
            "resource location {}: expected a file: URI",
            hiirs_config::shorten(&uri)
        )
    })?;
    Config::load(&dir.join(crate::package::CONFIG_FILE)).map_err(|e| e.to_string())
}

/// A C string argument, or "" for null.
unsafe fn text_of(s: *const c_char) -> String {
    if s.is_null() {
        String::new()
    } else {
        // SAFETY: as above.
        unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
    }
}

/// `fmi2GetTypesPlatform`: The platform of the types header: "default".
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: The FMI version: "2.0".
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: A new instance of the model whose GUID is given (co-simulation only), its start values read from `resources/config.toml` at the resource location; null, logged, on failure.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    let result = catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: the host's callback table, copied.
        let callbacks = unsafe { *functions };
        let name_text = unsafe { text_of(instance_name) };
        let name = CString::new(name_text).unwrap_or_default();
        let fail = |text: &str| {
            log_to(
                &callbacks,
                &name,
                ERROR,
                &format!("fmi2Instantiate: {text}"),
            );
            std::ptr::null_mut()
        };
        if fmu_type != CO_SIMULATION {
            return fail("only co-simulation (fmi2CoSimulation) is provided");
        }
        let guid = unsafe { text_of(guid) };
        let Some(model) = Model::from_guid(&guid) else {
            return fail(&format!(
                "GUID {} is not that of hiirs-struts or hiirs-halfcar of this binary (the \
                 modelDescription.xml and the binary come from different builds)",
                hiirs_config::shorten(&guid)
            ));
        };
        let start = match resource_config(resource_location) {
            Ok(config) => config,
            Err(text) => return fail(&text),
        };
        let instance = Box::new(Instance {
            name,
            callbacks,
            debug_logging: logging_on != 0,
            state: State::Instantiated,
            slave: Slave::new(model, start.clone()),
            start,
        });
        Box::into_raw(instance) as *mut c_void
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: Frees an instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: a component from fmi2Instantiate, freed once (the host's duty).
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
    }
}

/// `fmi2SetDebugLogging`: Turns the informational messages on or off (errors are always logged).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: as in with_instance.
    let instance = unsafe { &mut *(c as *mut Instance) };
    instance.debug_logging = logging_on != 0;
    OK
}

/// `fmi2SetupExperiment`: Start time, and the host's relative tolerance in place of `simulation.relative_tolerance`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    tolerance_defined: c_int,
    tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> Status {
    unsafe {
        with_instance(c, Call::SetupExperiment, |i| {
            let tol = (tolerance_defined != 0).then_some(tolerance);
            i.slave.setup(start_time, tol)
        })
    }
}

/// `fmi2EnterInitializationMode`: Enters the initialisation mode.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Status {
    unsafe { with_instance(c, Call::EnterInitializationMode, |_| Ok(())) }
}

/// `fmi2ExitInitializationMode`: Validates the parameters and builds the model at its static equilibrium.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Status {
    unsafe { with_instance(c, Call::ExitInitializationMode, |i| i.slave.initialize()) }
}

/// `fmi2Terminate`: Ends the simulation (the values stay readable).
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Status {
    unsafe { with_instance(c, Call::Terminate, |_| Ok(())) }
}

/// `fmi2Reset`: Back to the state after instantiation, with the FMU's start values.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Status {
    unsafe {
        with_instance(c, Call::Reset, |i| {
            i.slave = Slave::new(i.slave.model(), i.start.clone());
            Ok(())
        })
    }
}

/// The `n` value references at `vr` (empty for `n = 0`).
unsafe fn references<'a>(vr: *const u32, n: usize) -> Result<&'a [u32], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if vr.is_null() {
        return Err("null value-reference array".into());
    }
    // SAFETY: the host's array of n value references.
    Ok(unsafe { std::slice::from_raw_parts(vr, n) })
}

fn unknown(model: Model, vr: u32) -> String {
    format!(
        "value reference {vr} is not a variable of {} (0 to {})",
        model.name(),
        model.variables().len() - 1
    )
}

/// `fmi2GetReal`: Reads parameters, inputs and outputs.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *mut f64,
) -> Status {
    unsafe {
        with_instance(c, Call::Get, |i| {
            let refs = references(vr, n)?;
            if n > 0 && value.is_null() {
                return Err("null value array".into());
            }
            let model = i.slave.model();
            for (k, &r) in refs.iter().enumerate() {
                let var = variable(model, r).ok_or_else(|| unknown(model, r))?;
                let v = i.slave.get(var)?;
                // SAFETY: the host's array of n values.
                *value.add(k) = v;
            }
            Ok(())
        })
    }
}

/// `fmi2SetReal`: Sets parameters (before the initialisation ends; each validated as the configuration validates it) and inputs.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    value: *const f64,
) -> Status {
    unsafe {
        with_instance(c, Call::Set, |i| {
            let refs = references(vr, n)?;
            if n > 0 && value.is_null() {
                return Err("null value array".into());
            }
            let model = i.slave.model();
            for (k, &r) in refs.iter().enumerate() {
                let var = variable(model, r).ok_or_else(|| unknown(model, r))?;
                if !i.slave.settable(var) {
                    return Err(match var.causality {
                        crate::variables::Causality::Output => {
                            format!("{} is an output: it cannot be set", var.name)
                        }
                        _ => format!(
                            "{} is a fixed parameter: set it before fmi2ExitInitializationMode",
                            var.name
                        ),
                    });
                }
                // SAFETY: the host's array of n values.
                i.slave.set(var, *value.add(k))?;
            }
            Ok(())
        })
    }
}

/// `fmi2SetRealInputDerivatives`: Sets the first derivatives of inputs, used over the next step.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    order: *const c_int,
    value: *const f64,
) -> Status {
    unsafe {
        with_instance(c, Call::Set, |i| {
            let refs = references(vr, n)?;
            if n > 0 && (value.is_null() || order.is_null()) {
                return Err("null order or value array".into());
            }
            let model = i.slave.model();
            for (k, &r) in refs.iter().enumerate() {
                let var = variable(model, r).ok_or_else(|| unknown(model, r))?;
                let o = *order.add(k);
                if o != 1 {
                    return Err(format!(
                        "derivative of order {o} of {}: only first derivatives are used",
                        var.name
                    ));
                }
                i.slave.set_derivative(var, *value.add(k))?;
            }
            Ok(())
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: Not provided (`maxOutputDerivativeOrder = 0`).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const u32,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Status {
    unsafe {
        with_instance(c, Call::Get, |_| {
            Err("output derivatives are not provided (maxOutputDerivativeOrder = 0)".into())
        })
    }
}

/// `fmi2DoStep`: Integrates over one communication step.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current: f64,
    step: f64,
    _no_set_prior_state: c_int,
) -> Status {
    unsafe { with_instance(c, Call::DoStep, |i| i.slave.step(current, step)) }
}

/// `fmi2CancelStep`: No asynchronous step exists to cancel: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> Status {
    unsafe {
        with_instance(c, Call::GetStatus, |_| {
            Err("no step to cancel: every fmi2DoStep completes before it returns".into())
        })
    }
}

/// An unsupported typed access: fine for no variables, an error naming the type otherwise.
unsafe fn no_variables_of(c: *mut c_void, call: Call, n: usize, kind: &str) -> Status {
    unsafe {
        with_instance(c, call, |i| {
            if n == 0 {
                Ok(())
            } else {
                Err(format!(
                    "{} has no {kind} variables",
                    i.slave.model().name()
                ))
            }
        })
    }
}

/// `fmi2GetInteger`: No Integer variables: fine for none, else `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *mut c_int,
) -> Status {
    unsafe { no_variables_of(c, Call::Get, n, "Integer") }
}

/// `fmi2GetBoolean`: No Boolean variables: fine for none, else `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *mut c_int,
) -> Status {
    unsafe { no_variables_of(c, Call::Get, n, "Boolean") }
}

/// `fmi2GetString`: No String variables: fine for none, else `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *mut *const c_char,
) -> Status {
    unsafe { no_variables_of(c, Call::Get, n, "String") }
}

/// `fmi2SetInteger`: No Integer variables: fine for none, else `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *const c_int,
) -> Status {
    unsafe { no_variables_of(c, Call::Set, n, "Integer") }
}

/// `fmi2SetBoolean`: No Boolean variables: fine for none, else `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *const c_int,
) -> Status {
    unsafe { no_variables_of(c, Call::Set, n, "Boolean") }
}

/// `fmi2SetString`: No String variables: fine for none, else `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const u32,
    n: usize,
    _value: *const *const c_char,
) -> Status {
    unsafe { no_variables_of(c, Call::Set, n, "String") }
}

/// `fmi2StatusKind`: `fmi2DoStepStatus`, `fmi2PendingStatus`, `fmi2LastSuccessfulTime`,
/// `fmi2Terminated`.
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

unsafe fn status_of(
    c: *mut c_void,
    kind: c_int,
    what: impl FnOnce(&Instance) -> Option<()>,
) -> Status {
    unsafe {
        with_instance(c, Call::GetStatus, |i| {
            what(i).ok_or_else(|| {
                format!("status kind {kind} is not provided: no step is ever pending")
            })
        })
    }
}

/// `fmi2GetStatus`: No step is ever pending: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: *mut c_void, kind: c_int, _value: *mut Status) -> Status {
    unsafe { status_of(c, kind, |_| None) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`: the time reached.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: *mut c_void, kind: c_int, value: *mut f64) -> Status {
    unsafe {
        status_of(c, kind, |i| {
            (kind == LAST_SUCCESSFUL_TIME && !value.is_null()).then(|| *value = i.slave.time())
        })
    }
}

/// `fmi2GetIntegerStatus`: No integer status: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: *mut c_void,
    kind: c_int,
    _value: *mut c_int,
) -> Status {
    unsafe { status_of(c, kind, |_| None) }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated`: false (the FMU never asks to stop).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut c_int,
) -> Status {
    unsafe {
        status_of(c, kind, |_| {
            (kind == TERMINATED && !value.is_null()).then(|| *value = 0)
        })
    }
}

/// `fmi2GetStringStatus`: No string status: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    kind: c_int,
    _value: *mut *const c_char,
) -> Status {
    unsafe { status_of(c, kind, |_| None) }
}

/// A function of an unprovided capability: `fmi2Error`, logged.
unsafe fn not_provided(c: *mut c_void, what: &str) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: as in with_instance.
    let instance = unsafe { &*(c as *const Instance) };
    instance.log(ERROR, &format!("{what} is not provided by this FMU"));
    ERROR
}

/// `fmi2GetFMUstate`: Not provided: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, _state: *mut *mut c_void) -> Status {
    unsafe { not_provided(c, "fmi2GetFMUstate (canGetAndSetFMUstate = false)") }
}

/// `fmi2SetFMUstate`: Not provided: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, _state: *mut c_void) -> Status {
    unsafe { not_provided(c, "fmi2SetFMUstate (canGetAndSetFMUstate = false)") }
}

/// `fmi2FreeFMUstate`: Not provided: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, _state: *mut *mut c_void) -> Status {
    unsafe { not_provided(c, "fmi2FreeFMUstate (canGetAndSetFMUstate = false)") }
}

/// `fmi2SerializedFMUstateSize`: Not provided: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    _state: *mut c_void,
    _size: *mut usize,
) -> Status {
    unsafe {
        not_provided(
            c,
            "fmi2SerializedFMUstateSize (canSerializeFMUstate = false)",
        )
    }
}

/// `fmi2SerializeFMUstate`: Not provided: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    _state: *mut c_void,
    _bytes: *mut c_char,
    _size: usize,
) -> Status {
    unsafe { not_provided(c, "fmi2SerializeFMUstate (canSerializeFMUstate = false)") }
}

/// `fmi2DeSerializeFMUstate`: Not provided: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    _bytes: *const c_char,
    _size: usize,
    _state: *mut *mut c_void,
) -> Status {
    unsafe { not_provided(c, "fmi2DeSerializeFMUstate (canSerializeFMUstate = false)") }
}

/// `fmi2GetDirectionalDerivative`: Not provided: `fmi2Error`.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _unknown: *const u32,
    _n_unknown: usize,
    _known: *const u32,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Status {
    unsafe {
        not_provided(
            c,
            "fmi2GetDirectionalDerivative (providesDirectionalDerivative = false)",
        )
    }
}

#[cfg(test)]
mod tests;
