//! Hypervolume and IGD on hand-checkable sets.

use hiirs_optim::indicators::{hypervolume, igd, igd_plus};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn hypervolume_2d_single_point_is_its_box() {
    let hv = hypervolume(&[vec![0.25, 0.5]], &[1.0, 1.0]).unwrap();
    assert!(close(hv, 0.75 * 0.5), "{hv}");
}

#[test]
fn hypervolume_2d_two_overlapping_boxes() {
    // Boxes [1,3]x[2,3] (area 2) and [2,3]x[1,3] (area 2) overlap in [2,3]x[2,3] (area 1).
    let hv = hypervolume(&[vec![1.0, 2.0], vec![2.0, 1.0]], &[3.0, 3.0]).unwrap();
    assert!(close(hv, 3.0), "{hv}");
}

#[test]
fn hypervolume_2d_staircase() {
    // Points (1,3), (2,2), (3,1) with reference (4,4): 3 + 2 + 1 = 6 unit cells.
    let pts = vec![vec![1.0, 3.0], vec![2.0, 2.0], vec![3.0, 1.0]];
    assert!(close(hypervolume(&pts, &[4.0, 4.0]).unwrap(), 6.0));
}

#[test]
fn hypervolume_3d_single_point_and_two_boxes() {
    let hv = hypervolume(&[vec![0.0, 0.0, 0.0]], &[1.0, 2.0, 3.0]).unwrap();
    assert!(close(hv, 6.0), "{hv}");
    // [0,2]x[1,2]x[0,2] (vol 4) and [1,2]x[0,2]x[1,2] (vol 2) overlap in [1,2]x[1,2]x[1,2] (vol 1).
    let hv = hypervolume(
        &[vec![0.0, 1.0, 0.0], vec![1.0, 0.0, 1.0]],
        &[2.0, 2.0, 2.0],
    )
    .unwrap();
    assert!(close(hv, 5.0), "{hv}");
}

#[test]
fn hypervolume_3d_known_case() {
    // Three slabs such as [0,2]x[1,2]x[1,2] (volume 2 each) pairwise overlapping in the cube
    // [1,2]^3, plus the box of (0.5, 0.5, 1.5).
    let pts = vec![
        vec![0.0, 1.0, 1.0],
        vec![1.0, 0.0, 1.0],
        vec![1.0, 1.0, 0.0],
        vec![0.5, 0.5, 1.5],
    ];
    let r = [2.0, 2.0, 2.0];
    let hv = hypervolume(&pts, &r).unwrap();
    // Brute force on a grid of 0.5-cells (all coordinates are multiples of 0.5).
    let mut cells = 0usize;
    for i in 0..4 {
        for j in 0..4 {
            for k in 0..4 {
                let c = [
                    0.5 * i as f64 + 0.25,
                    0.5 * j as f64 + 0.25,
                    0.5 * k as f64 + 0.25,
                ];
                if pts.iter().any(|p| p.iter().zip(&c).all(|(a, b)| a <= b)) {
                    cells += 1;
                }
            }
        }
    }
    assert!(
        close(hv, cells as f64 * 0.125),
        "{hv} vs {}",
        cells as f64 * 0.125
    );
    // By hand: inclusion–exclusion 3*2 - 3*1 + 1 = 4 for the slabs, plus the part of the
    // fourth box outside them, [0.5,1]x[0.5,1]x[1.5,2] = 0.125.
    assert!(close(hv, 4.125), "{hv}");
}

#[test]
fn hypervolume_is_invariant_to_order_and_dominated_points() {
    let front = vec![
        vec![0.1, 0.9, 0.5],
        vec![0.5, 0.5, 0.5],
        vec![0.9, 0.1, 0.3],
        vec![0.3, 0.3, 0.9],
        vec![0.7, 0.6, 0.1],
    ];
    let r = [1.0, 1.0, 1.0];
    let hv = hypervolume(&front, &r).unwrap();
    let mut reversed = front.clone();
    reversed.reverse();
    assert_eq!(hypervolume(&reversed, &r).unwrap().to_bits(), hv.to_bits());
    let mut with_dominated = front.clone();
    with_dominated.push(vec![0.6, 0.6, 0.6]);
    with_dominated.push(vec![0.5, 0.5, 0.5]);
    with_dominated.push(vec![1.5, 0.0, 0.0]); // outside the reference box: contributes nothing
    with_dominated.swap(0, 6);
    assert!(close(hypervolume(&with_dominated, &r).unwrap(), hv));
    let front2: Vec<Vec<f64>> = front.iter().map(|p| p[..2].to_vec()).collect();
    let hv2 = hypervolume(&front2, &[1.0, 1.0]).unwrap();
    let mut f2r = front2.clone();
    f2r.rotate_left(2);
    f2r.push(vec![0.95, 0.95]);
    assert!(close(hypervolume(&f2r, &[1.0, 1.0]).unwrap(), hv2));
}

#[test]
fn hypervolume_rejects_bad_input() {
    assert!(hypervolume(&[vec![0.0, 0.0]], &[]).is_err());
    assert!(hypervolume(&[vec![0.0]], &[1.0, 1.0]).is_err());
    assert!(hypervolume(&[vec![0.0, 0.0]], &[f64::NAN, 1.0]).is_err());
    assert_eq!(hypervolume(&[], &[1.0, 1.0]).unwrap(), 0.0);
}

#[test]
fn igd_is_zero_on_the_reference_and_positive_off_it() {
    let reference: Vec<Vec<f64>> = (0..11)
        .map(|i| {
            let f1 = i as f64 / 10.0;
            vec![f1, 1.0 - f1.sqrt()]
        })
        .collect();
    assert_eq!(igd(&reference, &reference).unwrap(), 0.0);
    assert_eq!(igd_plus(&reference, &reference).unwrap(), 0.0);
    let shifted: Vec<Vec<f64>> = reference.iter().map(|p| vec![p[0] + 0.1, p[1]]).collect();
    let v = igd(&shifted, &reference).unwrap();
    assert!(v > 0.0 && v <= 0.1 + 1e-12, "{v}");
    // IGD+ ignores the parts of the distance where the approximation is better.
    let better: Vec<Vec<f64>> = reference.iter().map(|p| vec![p[0] - 0.1, p[1]]).collect();
    assert_eq!(igd_plus(&better, &reference).unwrap(), 0.0);
    assert!(igd(&[], &reference).is_err());
    assert!(igd(&[vec![0.0]], &reference).is_err());
}
