//! The test command's share of the accuracy study: 2 x 10^5 inputs per family (10^6 per
//! function) and every special pair, at most 2 ulps from the reference (the crate docs); the
//! special values bit for bit as libm. The runs of 10^8 are the binary's (ACCURACY.md).
use elementary_accuracy::{Family, check_reference, run, special32, special64};

const N: u64 = 200_000;
const BOUND: f64 = 2.0;

#[test]
fn atan2_f64_within_2_ulps() {
    check_reference();
    for (i, fam) in Family::ALL.into_iter().enumerate() {
        let s = run(fam, true, N, 0x7E57 + i as u64, 1);
        assert!(
            s.max_ulps <= BOUND,
            "atan2, {}: {} ulps at {:?}",
            fam.name(),
            s.max_ulps,
            s.worst
        );
    }
    let (s, bad) = special64();
    assert!(bad.is_empty(), "special values unlike libm: {bad:?}");
    assert!(s.max_ulps <= BOUND, "special pairs: {:?}", s.worst);
}

#[test]
fn atan2f_f32_within_2_ulps() {
    for (i, fam) in Family::ALL.into_iter().enumerate() {
        let s = run(fam, false, N, 0x7E57 + i as u64, 1);
        assert!(
            s.max_ulps <= BOUND,
            "atan2f, {}: {} ulps at {:?}",
            fam.name(),
            s.max_ulps,
            s.worst
        );
    }
    let (s, bad) = special32();
    assert!(bad.is_empty(), "special values unlike libm: {bad:?}");
    assert!(s.max_ulps <= BOUND, "special pairs: {:?}", s.worst);
}
