use std::ptr::null;

use super::*;
use crate::package::config_text;

/// An instance from the C API of the model, its resources in a temporary folder.
fn instantiate(model: Model, dir: &std::path::Path) -> *mut c_void {
    let resources = dir.join("resources");
    std::fs::create_dir_all(&resources).unwrap();
    std::fs::write(
        resources.join(CONFIG_FILE_NAME),
        config_text(&Config::default()),
    )
    .unwrap();
    let uri = CString::new(format!("file://{}", resources.display())).unwrap();
    let guid = CString::new(model.guid()).unwrap();
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    unsafe {
        fmi2Instantiate(
            c"test".as_ptr(),
            CO_SIMULATION,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        )
    }
}

const CONFIG_FILE_NAME: &str = crate::package::CONFIG_FILE;

fn vr(model: Model, name: &str) -> u32 {
    model
        .variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap() as u32
}

/// The standard sequence through the C API steps the model; calls out of order get
/// fmi2Error and leave the instance usable; a bad parameter gets fmi2Error; reset brings the
/// start values back; a wrong GUID or a missing resource gives no instance.
#[test]
fn the_c_api_follows_the_state_machine() {
    let dir = tempfile::tempdir().unwrap();
    let model = Model::Struts;
    let c = instantiate(model, dir.path());
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), ERROR);
        assert_eq!(fmi2ExitInitializationMode(c), ERROR);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        let bore = vr(model, "hiirs.cylinder_bore");
        assert_eq!(fmi2SetReal(c, &bore, 1, &-0.5), ERROR);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2EnterInitializationMode(c), ERROR);
        let comp = vr(model, "compression_velocity_left");
        assert_eq!(fmi2SetReal(c, &comp, 1, &0.2), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        for k in 0..20 {
            assert_eq!(fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 0), OK);
        }
        let force = vr(model, "strut_force_left");
        let mut value = 0.0;
        assert_eq!(fmi2GetReal(c, &force, 1, &mut value), OK);
        // Compressing at 0.2 m/s for 20 ms: the strut resists.
        assert!(value > 10.0, "{value}");
        assert_eq!(fmi2SetReal(c, &bore, 1, &0.05), ERROR, "fixed after init");
        assert_eq!(
            fmi2DoStep(c, 0.5, 1e-3, 0),
            ERROR,
            "wrong communication point"
        );
        assert_eq!(fmi2DoStep(c, 0.021, 1e-3, 0), ERROR, "in the error state");
        assert_eq!(fmi2GetInteger(c, null(), 0, std::ptr::null_mut()), OK);
        assert_eq!(fmi2GetInteger(c, &force, 1, &mut 0), ERROR);
        assert_eq!(fmi2CancelStep(c), ERROR);
        assert_eq!(fmi2Reset(c), OK);
        let mut start = 0.0;
        assert_eq!(
            fmi2GetReal(c, &bore, 1, &mut start),
            ERROR,
            "not in instantiated"
        );
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2GetReal(c, &bore, 1, &mut start), OK);
        assert_eq!(start, Config::default().hiirs.cylinder_bore);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), OK);
        assert_eq!(fmi2Terminate(c), OK);
        assert_eq!(fmi2DoStep(c, 1e-3, 1e-3, 0), ERROR);
        fmi2FreeInstance(c);
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 1e-3, 0), ERROR);
    }
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let missing = CString::new(format!("file://{}/nowhere", dir.path().display())).unwrap();
    for (guid, uri) in [
        (c"{not-a-guid}".to_owned(), missing.clone()),
        (CString::new(Model::HalfCar.guid()).unwrap(), missing),
    ] {
        let c = unsafe {
            fmi2Instantiate(
                c"bad".as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                uri.as_ptr(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(c.is_null());
    }
}

/// `file:` URIs in the forms hosts give, with percent escapes.
#[test]
fn file_uris_give_their_paths() {
    let p = |s: &str| path_of_uri(s).map(|p| p.display().to_string());
    assert_eq!(
        p("file:///tmp/a%20b/resources").as_deref(),
        Some("/tmp/a b/resources")
    );
    assert_eq!(p("file:/tmp/x").as_deref(), Some("/tmp/x"));
    assert_eq!(p("file://localhost/tmp/x").as_deref(), Some("/tmp/x"));
    assert_eq!(p("http://x/y"), None);
}
