//! The test command's share of the twins' comparison: `atan2_scalar` / `atan2f_scalar` against
//! `atan2` / `atan2f` bit for bit, 10^6 pairs per family of `Family::TWINS` and every twin special
//! pair (NaN results compared bit for bit too). The runs of 10^8 are the binary's (`-- 1e8 twins`,
//! ACCURACY.md).
use elementary_accuracy::{Family, twin_specials32, twin_specials64, twins};

const N: u64 = 1_000_000;

#[test]
fn atan2_scalar_same_bits() {
    for (i, fam) in Family::TWINS.into_iter().enumerate() {
        let t = twins(fam, true, N, 0x7_1115 + i as u64);
        assert_eq!(t.n, N);
        assert_eq!(t.differ, 0, "atan2_scalar, {}: {t:?}", fam.name());
    }
    let t = twin_specials64();
    assert_eq!(t.differ, 0, "atan2_scalar, special pairs: {t:?}");
}

#[test]
fn atan2f_scalar_same_bits() {
    for (i, fam) in Family::TWINS.into_iter().enumerate() {
        let t = twins(fam, false, N, 0x7_1115 + i as u64);
        assert_eq!(t.n, N);
        assert_eq!(t.differ, 0, "atan2f_scalar, {}: {t:?}", fam.name());
    }
    let t = twin_specials32();
    assert_eq!(t.differ, 0, "atan2f_scalar, special pairs: {t:?}");
}
