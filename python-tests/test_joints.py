"""Joint angles from motion capture (issue 28): dual_euler.joints and dual_euler.dask.study on
synthetic captures of known joint angles (the mocap crate's synthetic::capture), written to
real .c3d files by ezc3d and by the mocap crate's writer, read back and compared with the
known values; arrays equal files; a missing marker invalidates its frame only; mirrored data
gives the same clinical columns; map errors name the landmark, joint and label; the moments'
two projections; the study on a LocalCluster equals the trials one by one."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import dual_euler as de

TOML = de._native.EXAMPLE_MAP_TOML
JOINTS = ["hip", "knee", "ankle"]
KEYS = [(s, j) for j in JOINTS for s in ("right", "left")]
FRAMES, RATE = 240, 200.0

#: Bound on the recovered angles (degrees) after float32 storage of marker positions of about
#: 1 m (rounding ~6e-5 mm over segment lengths of ~100 mm: ~1e-4 deg measured).
F32_DEG = 1e-3
#: Bound on the recovered translations (mm) after float32 storage.
F32_MM = 1e-3


def synthetic(joints=JOINTS, frames=FRAMES, rate=RATE, toml=TOML):
    flat, labels, rate, unit, known = de._native.synthetic_capture(list(joints), toml, frames, rate)
    return flat.reshape(frames, len(labels), 3), labels, rate, unit, known


@pytest.fixture(scope="module")
def trial():
    return synthetic()


def write_ezc3d(path, points, labels, rate, unit):
    ezc3d = pytest.importorskip("ezc3d")
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [rate]
    c["parameters"]["POINT"]["LABELS"]["value"] = list(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = [unit]
    data = np.ones((4, len(labels), points.shape[0]))
    data[:3] = points.transpose(2, 1, 0)
    c["data"]["points"] = data
    c.write(str(path))


def write_native(path, points, labels, rate, unit):
    de._native.write_c3d(str(path), list(labels), rate, unit, np.ascontiguousarray(points).reshape(-1))


def assert_recovers(res, known, deg, mm, frames=None):
    assert res.keys == KEYS
    for key in KEYS:
        status = res.status[key] if frames is None else res.status[key][frames]
        assert np.all(status == "regular"), (key, np.unique(status))
        a, t = np.degrees(known[key][0]), known[key][1]
        got_a, got_t = res.angles[key], res.translations[key]
        if frames is not None:
            a, t, got_a, got_t = a[frames], t[frames], got_a[frames], got_t[frames]
        assert np.abs(got_a - a).max() < deg, key
        assert np.abs(got_t - t).max() < mm, key
        assert np.ptp(a, axis=0).min() > 20  # the motions are real motions


def test_arrays_recover_the_known_angles(trial):
    points, labels, rate, unit, known = trial
    res = de.joints((points, labels, rate, unit), TOML)
    assert_recovers(res, known, 1e-9, 1e-9)
    assert res.angle_names["right", "hip"] == ("flexion", "adduction", "internal_rotation")
    np.testing.assert_array_equal(res.time, np.arange(FRAMES) / RATE)
    rad = de.joints({"points": points, "labels": labels, "rate": rate, "unit": unit}, TOML,
                    degrees=False)
    for key in KEYS:
        assert np.abs(rad.angles[key] - known[key][0]).max() < 1e-11


@pytest.mark.parametrize("writer", [write_ezc3d, write_native], ids=["ezc3d", "mocap"])
def test_c3d_files_recover_the_known_angles(tmp_path, trial, writer):
    points, labels, rate, unit, known = trial
    path = tmp_path / "trial.c3d"
    writer(path, points, labels, rate, unit)
    res = de.joints(path, TOML)  # a pathlib.Path
    assert res.rate == RATE and res.unit == "mm" and res.frames == FRAMES
    assert_recovers(res, known, F32_DEG, F32_MM)
    # The file's float32 points as arrays give the same answer, bit for bit.
    f32 = points.astype(np.float32).astype(np.float64)
    arr = de.joints((f32, labels, rate, unit), TOML)
    for key in KEYS:
        np.testing.assert_array_equal(arr.angles[key], res.angles[key])
        np.testing.assert_array_equal(arr.translations[key], res.translations[key])
    np.testing.assert_array_equal(arr.table["right_knee_flexion"], res.table["right_knee_flexion"])


def test_an_ezc3d_object_equals_its_file(tmp_path, trial):
    ezc3d = pytest.importorskip("ezc3d")
    points, labels, rate, unit, _ = trial
    points = points.copy()
    points[9, labels.index("LKNE")] = np.nan
    path = tmp_path / "trial.c3d"
    write_ezc3d(path, points, labels, rate, unit)
    a, b = de.joints(str(path), TOML), de.joints(ezc3d.c3d(str(path)), TOML)
    for key in KEYS:
        np.testing.assert_array_equal(a.angles[key], b.angles[key])
        np.testing.assert_array_equal(a.status[key], b.status[key])
    assert a.status["left", "knee"][9] == "invalid"


@pytest.mark.parametrize("writer", [write_ezc3d, write_native, None], ids=["ezc3d", "mocap", "arrays"])
def test_a_missing_marker_invalidates_its_frame_only(tmp_path, trial, writer):
    points, labels, rate, unit, known = trial
    gap = points.copy()
    gap[17, labels.index("RKNE")] = np.nan  # LE on the right: the femur (hip, knee)
    gap[40, labels.index("LHEE")] = np.nan  # CA on the left: the foot (ankle)
    if writer is None:
        full, res = (de.joints((p, labels, rate, unit), TOML) for p in (points, gap))
    else:
        writer(tmp_path / "full.c3d", points, labels, rate, unit)
        writer(tmp_path / "gap.c3d", gap, labels, rate, unit)
        full, res = de.joints(tmp_path / "full.c3d", TOML), de.joints(tmp_path / "gap.c3d", TOML)
    hit = {("right", "hip"): 17, ("right", "knee"): 17, ("left", "ankle"): 40}
    for key in KEYS:
        bad = np.flatnonzero(res.status[key] != "regular")
        assert bad.tolist() == ([hit[key]] if key in hit else []), key
        keep = np.ones(FRAMES, bool)
        if key in hit:
            keep[hit[key]] = False
            assert np.all(np.isnan(res.angles[key][hit[key]]))
            assert np.all(np.isnan(res.translations[key][hit[key]]))
        # Every other frame is the answer without the gap.
        np.testing.assert_array_equal(res.angles[key][keep], full.angles[key][keep])
    df = res.to_dataframe()
    assert df["right_knee_status"][17] == "invalid" and np.isnan(df["right_knee_flexion"][17])
    with pytest.raises(ValueError, match="right hip: frame 17 is invalid"):
        de.joints((gap, labels, rate, unit), TOML, errors="raise")


def mirror(points, labels):
    """The capture seen in a mirror (the lab's z negated) with the sides' labels swapped."""
    swap = {}
    for lab in labels:
        other = {"R": "L", "L": "R"}.get(lab[:1], "") + lab[1:]
        if lab[:1] in "RL" and other in labels:
            swap[lab] = other
    m = points.copy()
    m[..., 2] *= -1
    return m, [swap.get(lab, lab) for lab in labels]


def test_mirrored_data_gives_the_same_clinical_columns(trial):
    points, labels, rate, unit, _ = trial
    res = de.joints((points, labels, rate, unit), TOML)
    mp, ml = mirror(points, labels)
    assert ml != labels
    mir = de.joints((mp, ml, rate, unit), TOML)
    a, b = res.to_dataframe(), mir.to_dataframe()
    for side, other in (("right", "left"), ("left", "right")):
        for col in a.columns:
            if col.startswith(side + "_"):
                twin = other + col[len(side):]
                if col.endswith("_status"):
                    assert (a[col] == b[twin]).all(), col
                else:
                    np.testing.assert_allclose(b[twin], a[col], rtol=0, atol=1e-9, err_msg=col)


def test_map_errors_name_the_landmark_the_joint_and_the_label(trial):
    points, labels, rate, unit, _ = trial
    cap = (points, labels, rate, unit)
    no_le = TOML.replace('LE = "RKNE"', "")
    with pytest.raises(ValueError, match=r"no landmark LE .*joint knee needs on the right side"):
        de.joints(cap, no_le, ["knee"])
    with pytest.raises(ValueError, match=r"no landmark LE .*joint hip needs on the right side"):
        de.joints(cap, no_le)
    de.joints(cap, no_le, sides=["left"])  # the left side does not read it
    with pytest.raises(ValueError, match=r'label "RKNX" \(landmark LE, \[right\] of the marker map\) is not in the capture'):
        de.joints(cap, TOML.replace('"RKNE"', '"RKNX"'))
    with pytest.raises(ValueError, match="unknown joint|wrist"):
        de.joints(cap, TOML, ["wrist"])
    with pytest.raises(ValueError, match="side"):
        de.joints(cap, TOML, sides=["middle"])
    with pytest.raises(ValueError, match="marker map"):
        de.joints(cap, "[right]\nLE = 3\n")
    with pytest.raises(ValueError, match="no_such_map.toml"):
        de.joints(cap, "no_such_map.toml")
    with pytest.raises(ValueError, match="errors"):
        de.joints(cap, TOML, errors="ignore")


def test_a_dict_map_and_a_file_map_equal_the_text(tmp_path, trial):
    tomllib = pytest.importorskip("tomllib")
    points, labels, rate, unit, _ = trial
    cap = (points, labels, rate, unit)
    ref = de.joints(cap, TOML)
    as_dict = tomllib.loads(TOML)
    as_dict["right"]["CA"] = ["RHEE", "RHEE"]  # a midpoint of labels
    (tmp_path / "map.toml").write_text(TOML)
    for m in (as_dict, tmp_path / "map.toml", str(tmp_path / "map.toml")):
        got = de.joints(cap, m)
        for key in KEYS:
            np.testing.assert_array_equal(got.angles[key], ref.angles[key])


def test_moments_both_ways(trial):
    points, labels, rate, unit, known = trial
    rng = np.random.default_rng(28)
    m = rng.normal(0, 50, (FRAMES, 3))
    res = de.joints((points, labels, rate, unit), TOML, moments={("right", "knee"): m, ("left", "hip"): 2 * m})
    assert set(res.moments_orthogonal) == {("right", "knee"), ("left", "hip")}
    n, o = res.moments_nonorthogonal["right", "knee"], res.moments_orthogonal["right", "knee"]
    assert n.shape == o.shape == (FRAMES, 3)
    # The floating axis e2 is orthogonal to e1 and e3, which meet at 90 deg + the middle angle:
    # o2 = n2, o1 = n1 + c n3, o3 = c n1 + n3 with c = e1 . e3 = -+sin(adduction).
    np.testing.assert_allclose(o[:, 1], n[:, 1], atol=1e-9)
    c = np.sin(known["right", "knee"][0][:, 1])
    c = c * np.sign(np.sum((o[:, 0] - n[:, 0]) * n[:, 2] * c))
    np.testing.assert_allclose(o[:, 0], n[:, 0] + c * n[:, 2], atol=1e-8)
    np.testing.assert_allclose(o[:, 2], c * n[:, 0] + n[:, 2], atol=1e-8)
    assert np.abs(o - n).max() > 1  # the two readings differ
    # Power: |M|^2 = sum n_i o_i (M = sum n_i e_i, o_i = M . e_i).
    np.testing.assert_allclose(np.sum(n * o, axis=1), np.sum(m * m, axis=1), rtol=1e-12)
    nh, oh = res.moments_nonorthogonal["left", "hip"], res.moments_orthogonal["left", "hip"]
    np.testing.assert_allclose(np.sum(nh * oh, axis=1), 4 * np.sum(m * m, axis=1), rtol=1e-12)
    with pytest.raises(ValueError, match="moments"):
        de.joints((points, labels, rate, unit), TOML, moments={("right", "elbow"): m})
    with pytest.raises(ValueError, match=r"expected \(240, 3\)"):
        de.joints((points, labels, rate, unit), TOML, moments={("right", "knee"): m[:10]})


def test_table_has_the_clis_columns(trial):
    points, labels, rate, unit, _ = trial
    res = de.joints((points, labels, rate, unit), TOML)
    df = res.to_dataframe()
    cols = ["frame", "time"]
    for j in JOINTS:
        for s in ("right", "left"):
            names = res.angle_names[s, j]
            cols += [f"{s}_{j}_{a}" for a in names] + [f"{s}_{j}_e{i}" for i in (1, 2, 3)] + [f"{s}_{j}_status"]
    assert list(df.columns) == cols == res.columns
    assert "right_knee_flexion" in cols and "left_ankle_dorsiflexion" in cols
    assert df.shape == (FRAMES, 2 + 7 * 6)
    np.testing.assert_array_equal(df["left_hip_e2"], res.translations["left", "hip"][:, 1])


def cli():
    """The CLI the test command built (``scripts/test`` sets ``DUAL_EULER_CLI`` to the debug
    binary ``cargo test`` just built): a binary found elsewhere may be an older build."""
    c = os.environ.get("DUAL_EULER_CLI")
    if c and os.path.exists(c):
        return c
    pytest.skip("DUAL_EULER_CLI names no dual-euler binary (scripts/test sets it)")


def test_the_table_equals_the_clis_csv(tmp_path, trial):
    pd = pytest.importorskip("pandas")
    exe = cli()
    points, labels, rate, unit, _ = trial
    gap = points.copy()
    gap[3, labels.index("RANK")] = np.nan
    write_native(tmp_path / "t.c3d", gap, labels, rate, unit)
    (tmp_path / "map.toml").write_text(TOML)
    subprocess.run([exe, "joints", str(tmp_path / "t.c3d"), "--markers", str(tmp_path / "map.toml"),
                    "--out", str(tmp_path / "cli.csv")], check=True)
    theirs = pd.read_csv(tmp_path / "cli.csv")
    ours = de.joints(tmp_path / "t.c3d", tmp_path / "map.toml").to_dataframe()
    assert list(theirs.columns) == list(ours.columns)
    for c in ours.columns:
        if c.endswith("_status"):
            assert (theirs[c] == ours[c]).all(), c
        else:
            # Rust writes the shortest round-tripping decimal: the same float64.
            np.testing.assert_array_equal(theirs[c].to_numpy(float), ours[c].to_numpy(float), err_msg=c)


def write_study(folder, sizes):
    folder.mkdir()
    for i, n in enumerate(sizes):
        p, labels, rate, unit, _ = synthetic(frames=n)
        p = p.copy()
        p[i, labels.index("RTOE")] = np.nan
        write_native(folder / f"s{i:02d}.c3d", p, labels, rate, unit)
    return sorted(folder.glob("*.c3d"))


def test_study_equals_the_trials_one_by_one(tmp_path):
    pytest.importorskip("pandas")
    dd = pytest.importorskip("dual_euler.dask")
    paths = write_study(tmp_path / "study", [60, 90, 75])
    ref = [de.joints(p, TOML).to_dataframe() for p in paths]
    df = dd.study(tmp_path / "study", TOML, scheduler="sync", out=tmp_path / "all.csv")
    assert list(df.columns) == ["trial"] + list(ref[0].columns)
    assert df["trial"].tolist() == sum(([p.stem] * len(r) for p, r in zip(paths, ref)), [])
    for p, r in zip(paths, ref):
        part = df[df["trial"] == p.stem].drop(columns="trial").reset_index(drop=True)
        assert part.equals(r)
    assert (tmp_path / "all.csv").exists()


@pytest.mark.filterwarnings("ignore:Sending large graph")
def test_study_on_a_local_cluster(tmp_path):
    pd = pytest.importorskip("pandas")
    distributed = pytest.importorskip("dask.distributed")
    dd = pytest.importorskip("dual_euler.dask")
    paths = write_study(tmp_path / "study", [120, 80, 100, 60])
    ref = pd.concat([de.joints(p, TOML).to_dataframe().assign(trial=p.stem) for p in paths],
                    ignore_index=True)
    ref = ref[["trial"] + [c for c in ref.columns if c != "trial"]]
    out = tmp_path / "study.out"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        df = dd.study([str(p) for p in paths], TOML, out=out)
    pd.testing.assert_frame_equal(df, ref, check_exact=True)
    try:
        import pyarrow  # noqa: F401
        back = pd.read_parquet(out)
    except ImportError:
        back = pd.read_csv(out, keep_default_na=False, na_values=["NaN"])
    assert list(back.columns) == list(ref.columns) and len(back) == len(ref)
    np.testing.assert_array_equal(back["left_knee_flexion"].to_numpy(float), ref["left_knee_flexion"].to_numpy(float))
    assert (back["right_ankle_status"] == ref["right_ankle_status"]).all()
    assert (ref["right_ankle_status"] == "invalid").sum() == 4  # one gap per trial (RTOE)


def test_descriptions_add_a_joint(tmp_path, trial):
    points, labels, rate, unit, _ = trial
    (tmp_path / "mine.toml").write_text('''
[joint.knee_gs]
source = "the knee with other names"
proximal = "femur"
distal = "tibia"
sequence = "ZXY"
proximal_point = ["LE", "ME"]
distal_point = ["MC", "LC"]
angles = [
  { name = "extension", sign = 1 },
  { name = "varus", sign = 1 },
  { name = "twist", sign = 1 },
]
''')
    cap = (points, labels, rate, unit)
    ref = de.joints(cap, TOML, ["knee"])
    got = de.joints(cap, TOML, ["knee_gs"], descriptions=[tmp_path / "mine.toml"])
    assert got.angle_names["left", "knee_gs"] == ("extension", "varus", "twist")
    assert "right_knee_gs_extension" in got.columns
    for s in ("right", "left"):
        np.testing.assert_array_equal(got.angles[s, "knee_gs"][:, 0], -ref.angles[s, "knee"][:, 0])
        np.testing.assert_array_equal(got.angles[s, "knee_gs"][:, 1:], ref.angles[s, "knee"][:, 1:])
    with pytest.raises(ValueError, match="knee_gs"):
        de.joints(cap, TOML, ["knee_gs"])
    (tmp_path / "bad.toml").write_text("[joint.x]\nnope = 1\n")
    with pytest.raises(ValueError, match="bad.toml: not a description file"):
        de.joints(cap, TOML, descriptions=[tmp_path / "bad.toml"])
