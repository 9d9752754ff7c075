//! Prints the linear and equivalent strut impedances of the default HIIRS.
use hiirs_model::{CircuitParams, EquivalentStrut, HiirsParams, HydraulicChain, StrutStatistics};

fn main() {
    let h = HiirsParams::default();
    let chain = HydraulicChain::new(&h).unwrap();
    let stats = StrutStatistics {
        velocity_variance: 0.1f64.powi(2),
        acceleration_variance: (0.1f64 * 40.0).powi(2),
        correlation: 0.3,
    };
    let e = EquivalentStrut::new(&h, &CircuitParams::default(), &stats).unwrap();
    println!("{:?}", e.operating_point());
    for f in [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 80.0] {
        let w = 2.0 * std::f64::consts::PI * f;
        let zl = chain.strut_with(w, None).unwrap().impedance;
        let (z, p) = e.response(w);
        println!(
            "{f:5} lin {:.4e} {:+.4e}j  eq b {:.4e} {:+.4e}j  r {:.4e} {:+.4e}j p {:?}",
            zl.re,
            zl.im,
            z[0].re,
            z[0].im,
            z[1].re,
            z[1].im,
            p[0].norm()
        );
    }
}
