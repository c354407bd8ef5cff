"""The accuracy bounds of ACCURACY.md, held on a committed sample: the study's first cases of
each family (fixed seed), against the 50-digit reference (mpmath)."""
import pathlib
import sys


sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "scripts"))
# Imported, not importorskip: a moved or broken study must fail the tests, not skip them.
import accuracy  # noqa: E402

# Largest composition residual promised per operation and family (ACCURACY.md): lengths up to
# 10, slides up to 10 in the constructed cases.
BOUNDS = {
    "euler ZXZ / random": 2e-15,
    "euler ZXZ / lock": 2e-15,
    "davenport / random": 4e-14,
    "davenport / lock": 4e-14,
    "davenport / boundary": 1e-12,
    # A far root of random lines can have slides of a few thousand (2400 in the full run's
    # worst case, 1.07e-12): composing it back costs a few ulps of the slide.
    "generalized dual / random": 2e-12,
    "generalized dual / boundary": 1e-9,
    # Nearly parallel lines: long slides, rounded to their own ulp (eps |d|, |d| up to ~1e8).
    "generalized dual / parallel": 1e-6,
    # Next to a lock the far root's slides are about length / distance: composing it back costs
    # eps * length / distance (ACCURACY.md, above the exactness bound for 1e-8..1e-4).
    "generalized dual / lock": 1e-8,
    "3C inverse / random": 2e-12,
    "3C inverse / boundary": 1e-9,
    "3C inverse / lock": 2e-9,
}


def test_sample_meets_the_bounds():
    out = accuracy.run(400)
    assert set(out) == set(BOUNDS)
    for key, bound in BOUNDS.items():
        assert out[key]["residual"]["max"] <= bound, (key, out[key])
