"""A SciPy user's habits give SciPy's answer or a clear error, never a silently different one
(issue 27, items 5 and 6): SciPy's argument order, ``order`` strings for Davenport sequences,
keyword-only options, ambiguous ``(4, 4)`` rotations refused, one field order for every result,
a single answer's other root, and error messages that name the item."""

import inspect

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import dual_euler as de

SEQS = ["ZXZ", "xyz", "YXZ", "zyz", "XYX", "zxy"]
AXES = np.eye(3)[[2, 0, 1]]  # z, x, y: orthogonal consecutive axes (SciPy's Davenport)


def angle_gap(a, b):
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))).max()


# --- SciPy's argument order -------------------------------------------------------------------


@pytest.mark.parametrize("seq", SEQS)
def test_from_euler_angles_in_scipys_order(seq):
    a = np.random.default_rng(1).uniform(-3, 3, (50, 3))
    ref = Rotation.from_euler(seq, a).as_matrix()
    assert np.abs(de.from_euler_angles(seq, a) - ref).max() < 1e-14
    # degrees third and positional, as in SciPy.
    deg = np.degrees(a)
    ref_deg = Rotation.from_euler(seq, deg, True).as_matrix()
    assert np.abs(de.from_euler_angles(seq, deg, True) - ref_deg).max() < 1e-14
    assert np.abs(ref_deg - ref).max() < 1e-14  # the case is a real degrees case


def test_from_euler_angles_old_order_raises():
    with pytest.raises(TypeError, match=r"seq: .*from_euler_angles\(seq, angles, degrees\)"):
        de.from_euler_angles([0.1, 0.2, 0.3], "ZXZ")
    with pytest.raises(TypeError, match="degrees: expected True or False"):
        de.from_euler_angles("ZXZ", [10, 20, 30], 1)


@pytest.mark.parametrize("seq", SEQS)
def test_euler_angles_third_positional_is_degrees(seq):
    r = Rotation.random(40, random_state=2)
    ours = de.euler_angles(r, seq, True)
    theirs = r.as_euler(seq, True)
    assert angle_gap(np.radians(ours), np.radians(theirs)) < 1e-9
    assert np.abs(ours).max() > 4  # degrees: the test tells them from radians
    dec = de.euler_decomposition(r.as_matrix(), seq, True)
    assert np.all(dec.status == "regular")
    assert angle_gap(np.radians(dec.angles[:, 0]), np.radians(theirs)) < 1e-9
    # The old positional both/workers are keyword-only now: a number where degrees goes raises.
    with pytest.raises(TypeError, match="degrees: expected True or False"):
        de.euler_decomposition(r, seq, 2)  # once workers=2
    with pytest.raises(TypeError):
        de.euler_angles(r, seq, False, 2)
    assert de.euler_angles(r, seq, both=True, workers=2).shape == (40, 2, 3)


# --- Davenport orders -------------------------------------------------------------------------


@pytest.mark.parametrize("order", ["intrinsic", "extrinsic", "i", "e"])
def test_davenport_orders_as_scipy(order):
    r = Rotation.random(60, random_state=3)
    res = de.davenport_angles(r, AXES, order, True)
    assert np.all(res.status == "regular")
    ref = r.as_davenport(AXES, order, True)
    assert angle_gap(np.radians(res.angles[:, 0]), np.radians(ref)) < 1e-9
    a = np.random.default_rng(4).uniform(-3, 3, (60, 3))
    ours = de.from_davenport_angles(AXES, order, a)
    assert np.abs(ours - Rotation.from_davenport(AXES, order, a).as_matrix()).max() < 1e-14
    deg = de.from_davenport_angles(AXES, order, np.degrees(a), True)
    assert np.abs(deg - ours).max() < 1e-14


def test_davenport_intrinsic_string_is_not_extrinsic():
    """The old signature read a third positional "intrinsic" as a truthy extrinsic flag."""
    r = Rotation.random(random_state=5)
    intrinsic = de.davenport_angles(r, AXES, "intrinsic", True).angles[0]
    extrinsic = de.davenport_angles(r, AXES, "extrinsic", True).angles[0]
    assert angle_gap(np.radians(intrinsic), np.radians(r.as_davenport(AXES, "intrinsic", True))) < 1e-9
    assert angle_gap(np.radians(intrinsic), np.radians(extrinsic)) > 1e-3


@pytest.mark.parametrize(
    "call",
    [
        lambda o: de.davenport_angles(np.eye(3), AXES, o),
        lambda o: de.from_davenport_angles(AXES, o, [0.1, 0.2, 0.3]),
        lambda o: de.follow_davenport(np.stack([np.eye(3)] * 2), AXES, o),
        lambda o: de.angle_rates([0.1, 0.2, 0.3], [1, 0, 0], axes=AXES, order=o),
        lambda o: de.angular_velocity([0.1, 0.2, 0.3], [1, 0, 0], axes=AXES, order=o),
    ],
    ids=["davenport_angles", "from_davenport_angles", "follow_davenport", "angle_rates", "angular_velocity"],
)
def test_a_bool_order_raises(call):
    for flag in (True, False, np.True_):
        with pytest.raises(TypeError, match="order='extrinsic' for extrinsic=True"):
            call(flag)
    with pytest.raises(ValueError, match="order: expected 'intrinsic'"):
        call("Extrinsic")
    call("e")  # accepted


def test_old_davenport_composition_order_raises():
    a = np.random.default_rng(6).uniform(-3, 3, (3, 3))  # three sets: shaped like axes
    with pytest.raises(TypeError, match="angles"):
        de.from_davenport_angles(a, AXES)  # the old (angles, axes)
    with pytest.raises(TypeError, match="order: expected 'intrinsic' or 'extrinsic', got ndarray"):
        de.from_davenport_angles(a, AXES, True)  # the old (angles, axes, extrinsic)


def test_rates_order_with_axes_and_convention_case():
    a, r = [0.3, 0.5, -0.2], [0.4, -1.0, 2.0]
    z, x = [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]
    for seq, order in (("ZXZ", "intrinsic"), ("zxz", "extrinsic")):
        by_seq = de.angular_velocity(a, r, seq)
        by_axes = de.angular_velocity(a, r, axes=[z, x, z], order=order)
        assert np.abs(by_seq - by_axes).max() < 1e-14
    assert np.abs(de.angular_velocity(a, r, "ZXZ") - de.angular_velocity(a, r, "zxz")).max() > 1e-3
    with pytest.raises(ValueError, match="names its order by its case"):
        de.angle_rates(a, r, "ZXZ", order="extrinsic")
    with pytest.raises(TypeError):
        de.angular_velocity(a, r, axes=[z, x, z], extrinsic=True)


# --- keyword-only options, one vocabulary -----------------------------------------------------

SCIPY_DEGREES = {"euler_angles", "euler_decomposition", "from_euler_angles", "davenport_angles",
                 "from_davenport_angles", "decompose", "kappa_angles"}
KEYWORD_ONLY = {"workers", "tolerances", "errors", "scalar_first", "both", "quaternions",
                "quaternion", "as_rotation", "seed", "body", "length", "max_slide"}
RATES = {"angular_velocity", "angle_rates"}


def public_callables():
    for name in de.__all__:
        obj = getattr(de, name)
        if inspect.isclass(obj) and not issubclass(obj, tuple):
            for m, f in vars(obj).items():
                if (not m.startswith("_") or m == "__init__") and callable(getattr(obj, m)):
                    yield f"{name}.{m}", getattr(obj, m)
        elif inspect.isfunction(obj):
            yield name, obj


def test_options_are_keyword_only_and_degrees_positional_only_where_scipy_has_it():
    seen = 0
    for name, f in public_callables():
        params = inspect.signature(f).parameters
        assert "extrinsic" not in params and "convention" not in params, name
        for p in params.values():
            if p.name in KEYWORD_ONLY or (p.name in ("axes", "order") and name in RATES):
                assert p.kind is p.KEYWORD_ONLY, (name, p.name)
            if p.name == "degrees":
                seen += 1
                want = p.POSITIONAL_OR_KEYWORD if name in SCIPY_DEGREES else p.KEYWORD_ONLY
                assert p.kind is want, (name, p.kind)
    assert seen > 20


# --- ambiguous shapes -------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call",
    [
        lambda x, **kw: de.euler_angles(x, "ZXZ", **kw),
        lambda x, **kw: de.euler_decomposition(x, "ZXZ", **kw).angles,
        lambda x, **kw: de.davenport_angles(x, AXES, **kw).angles,
        lambda x, **kw: de.follow_euler(x, "ZXZ", **kw).angles,
        lambda x, **kw: de.follow_davenport(x, AXES, **kw).angles,
    ],
    ids=["euler_angles", "euler_decomposition", "davenport_angles", "follow_euler", "follow_davenport"],
)
def test_a_4x4_rotation_argument_is_ambiguous(call):
    r = Rotation.random(4, random_state=7)
    t = np.tile(np.eye(4), (4, 1, 1))
    t[:, :3, :3] = r.as_matrix()
    for x in (t, t[0:1], r.as_quat()):  # (4, 4, 4), (1, 4, 4), (4, 4)
        with pytest.raises(ValueError, match=r"ambiguous.*t\[\.\.\., :3, :3\].*quaternions=True"):
            call(x)
    # Either meaning, said explicitly: the same answer as the rotations themselves.
    want = call(r.as_matrix())
    assert np.array_equal(call(t[:, :3, :3]), want)
    assert np.abs(call(r.as_quat(), quaternions=True) - want).max() < 1e-12
    assert np.abs(call(r) - want).max() < 1e-12  # a Rotation is never ambiguous
    with pytest.raises(ValueError, match=r"expected quaternions \(\.\.\., 4\)"):
        call(r.as_matrix(), quaternions=True)
    with pytest.raises(ValueError, match=r"expected matrices \(\.\.\., 3, 3\)"):
        call(r.as_quat(), quaternions=False)
    with pytest.raises(TypeError, match="quaternions: expected None, True or False"):
        call(r.as_quat(), quaternions="yes")


# --- one field order --------------------------------------------------------------------------


def test_every_result_has_values_status_residuals_locks_free_then_extras():
    order = {
        de.EulerResult: ("angles", "status", "residual", "lock_combination", "lock_value"),
        de.DavenportResult: ("angles", "status", "residual", "lock_combination", "lock_value"),
        de.DualZxzResult: ("angles", "slides", "status", "lock_combination", "lock_angle",
                           "lock_slide", "coaxial"),
        de.ScrewResult: ("angles", "slides", "status", "residual", "other_residual",
                         "lock_combination", "lock_value", "free_slides", "angle_free"),
        de.InverseResult: ("angles", "slides", "status", "residual", "other_residual",
                           "lock_combination", "lock_value", "free_slides", "angle_free",
                           "accepted", "reasons"),
        de.RatesResult: ("rates", "status", "residual", "free"),
        de.JointRatesResult: ("angle_rates", "slide_rates", "status", "residual",
                              "free_angle_rates", "free_slide_rates"),
        de.FollowResult: ("angles", "status", "carry"),
        de.FollowScrewResult: ("angles", "slides", "status", "found", "carry"),
        de.PoseFitResult: ("angles", "slides", "status", "residual", "distance", "exact",
                           "at_slide_bound", "orientation_first_distance", "length"),
    }
    for cls, fields in order.items():
        assert cls._fields == fields, cls.__name__
    # Positional unpacking of the two rotation results agrees.
    r = de.from_euler_angles("ZXZ", [0.3, 0.0, 0.2])  # a gimbal lock
    e_angles, e_status, e_residual, e_comb, e_value = de.euler_decomposition(r, "ZXZ")
    d_angles, d_status, d_residual, d_comb, d_value = de.davenport_angles(r, [[0, 0, 1], [1, 0, 0], [0, 0, 1]])
    assert e_status == d_status == "gimbal_lock" and e_comb == d_comb == "sum"
    assert abs(e_value - 0.5) < 1e-12 and abs(d_value - 0.5) < 1e-12
    assert 0 <= e_residual < 1e-15 and 0 <= d_residual < 1e-15


# --- a single answer's other root -------------------------------------------------------------


def single_screw_case(offset):
    """Line 3 locks with line 1 at ``a2 = -0.7``: ``offset`` from it the other root's slides
    grow like ``1 / offset`` and it is not exact (``"single"``)."""
    n1, n2 = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    n3 = Rotation.from_rotvec(0.7 * n2).apply(n1)
    lines = [(n1, [0, 0, 0]), (n2, [0, 1.0, 0]), (n3, [1.0, 0, 0.5])]
    return de.from_screw_angles([0.3, -0.7 + offset, 0.5], [1.0, 2.0, 3.0], lines), lines


@pytest.mark.parametrize("offset", [1e-8, 1e-6, 1e-4])
def test_screw_single_reports_the_other_root_and_its_residual(offset):
    t, lines = single_screw_case(offset)
    res = de.screw_angles(t, lines)
    assert res.status == "single"
    assert res.residual == 0.0
    back = [np.abs(de.from_screw_angles(res.angles[k], res.slides[k], lines) - t).max() for k in (0, 1)]
    assert back[0] < 1e-14  # the exact set
    assert np.abs(res.slides[1] - res.slides[0]).max() > 1e-3  # not the exact set twice
    assert res.other_residual > 1e-13
    assert res.other_residual == pytest.approx(back[1], rel=1e-6)
    # In a stack, and NaN for the other kinds.
    regular = de.from_screw_angles([0.3, 1.2, 0.5], [1.0, 2.0, 3.0], lines)
    both = de.screw_angles(np.stack([t, regular]), lines)
    assert list(both.status) == ["single", "regular"]
    assert both.other_residual[0] == res.other_residual and np.isnan(both.other_residual[1])
    assert np.array_equal(both.angles[0], res.angles)


@pytest.mark.parametrize("offset", [1e-8, 1e-6])
def test_three_c_single_reports_the_other_root(offset):
    robot = de.ThreeC([[0.5, 1], [-0.5, 1], [0, 1]])  # axis 3 parallel to axis 1 at theta2 = 0
    pose = robot.forward([0.3, offset, 0.5], [1, 2, 3])
    ik = robot.inverse(pose)
    assert ik.status == "single"
    back = [np.abs(robot.forward(ik.angles[k], ik.slides[k]) - pose).max() for k in (0, 1)]
    assert back[0] < 1e-14
    assert ik.other_residual > 1e-13 and ik.other_residual == pytest.approx(back[1], rel=1e-6)
    assert list(ik.accepted) == [True, False] and list(ik.reasons) == [None, None]
    regular = robot.inverse(robot.forward([0.3, 1.0, 0.5], [1, 2, 3]))
    assert regular.status == "regular" and np.isnan(regular.other_residual)


# --- error messages ---------------------------------------------------------------------------


def test_errors_name_the_index_or_the_single_item():
    bad = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match=r"^the rotation: .*not a rotation"):
        de.euler_angles(bad, "ZXZ", errors="raise")
    with pytest.raises(ValueError, match=r"^rotations\[1\]: .*not a rotation"):
        de.davenport_angles(np.stack([np.eye(3), bad]), AXES, errors="raise")
    t = np.eye(4)
    t[3, 0] = 1.0
    with pytest.raises(ValueError, match=r"^the rigid motion: "):
        de.dual_zxz_angles(t, errors="raise")
    with pytest.raises(ValueError, match=r"^transforms\[0, 1\]: "):
        de.dual_zxz_angles(np.stack([np.eye(4), t])[None], errors="raise")
    robot = de.ThreeC([[0.5, 1], [-0.5, 1], [0, 1]])
    with pytest.raises(ValueError, match=r"^the pose: "):
        robot.inverse(t, errors="raise")
    with pytest.raises(ValueError, match=r"^the angles: .*non-finite"):
        de.from_euler_angles("ZXZ", [0.0, np.nan, 0.0], errors="raise")


# --- record layouts named once (issue 27, item 3) ---------------------------------------------

RECORDS = ["ANGLE_RECORD", "RATE_RECORD", "DUAL_ZXZ_RECORD", "SCREW_RECORD", "FIT_RECORD",
           "TWIST_RECORD", "JOINT_RATE_RECORD", "FOLLOW_SCREW_RECORD", "INVERSE_RECORD",
           "FOLLOW_ROBOT_RECORD", "PROBLEM_RECORD", "PROBLEM_FOLLOW_RECORD"]


@pytest.mark.parametrize("name", RECORDS)
def test_native_record_layouts_are_contiguous_named_columns(name):
    from dual_euler import _native

    layout = getattr(_native, name)
    assert isinstance(layout, dict) and layout
    end = 0
    for field, (start, stop) in layout.items():
        assert isinstance(field, str) and field
        assert start == end and stop > start, (name, field)
        end = stop


def test_result_fields_are_read_from_record_fields_of_the_same_name():
    from dual_euler import _native

    for cls, layout, extra in (
        (de.ScrewResult, _native.SCREW_RECORD, set()),
        (de.InverseResult, _native.INVERSE_RECORD, {"reasons"}),
        (de.DualZxzResult, _native.DUAL_ZXZ_RECORD, set()),
        (de.PoseFitResult, _native.FIT_RECORD, set()),
        (de.JointRatesResult, _native.JOINT_RATE_RECORD, set()),
        (de.RatesResult, _native.RATE_RECORD, set()),
    ):
        assert set(cls._fields) - {"status"} - extra <= set(layout), cls.__name__
    # The inverse record starts with the screw record.
    screw = _native.SCREW_RECORD
    assert {k: _native.INVERSE_RECORD[k] for k in screw} == screw


def test_no_column_index_literal_in_the_python_layer():
    import pathlib
    import re

    pkg = pathlib.Path(de.__file__).parent
    slices = re.compile(r"\[\s*:\s*,\s*-?\d|\[\s*:\s*,\s*:\s*-?\d|rec\[[^\]]*\d")
    hits = [(p.name, i + 1, line.strip())
            for p in sorted(pkg.glob("*.py"))
            for i, line in enumerate(p.read_text().splitlines())
            if slices.search(line) and not line.lstrip().startswith(">>>")]
    assert hits == []


# --- one module per subject (issue 27, item 3) ------------------------------------------------

PUBLIC = [
    "euler_angles", "euler_decomposition", "from_euler_angles", "davenport_angles",
    "from_davenport_angles", "dual_zxz_angles", "from_dual_zxz_angles", "screw_angles",
    "from_screw_angles", "angular_velocity", "angle_rates", "screw_twist", "screw_joint_rates",
    "follow_euler", "follow_davenport", "follow_screws", "ThreeC", "EulerResult",
    "DavenportResult", "DualZxzResult", "ScrewResult", "InverseResult", "RatesResult",
    "JointRatesResult", "FollowResult", "FollowScrewResult", "PoseFitResult", "Tolerances",
    "nearest_in_pose", "KINDS", "STATUSES", "MAX_WORKERS", "ProblemResult", "PROBLEMS",
    "decompose", "follow", "kappa_angles", "joints", "JointsResult",
]
SUBJECTS = {
    "rotations": ["euler_angles", "euler_decomposition", "from_euler_angles", "davenport_angles",
                  "from_davenport_angles"],
    "motions": ["dual_zxz_angles", "from_dual_zxz_angles", "screw_angles", "from_screw_angles",
                "nearest_in_pose"],
    "rates": ["angular_velocity", "angle_rates", "screw_twist", "screw_joint_rates"],
    "follow": ["follow_euler", "follow_davenport", "follow_screws"],
    "robot": ["ThreeC"],
    "_problems": ["decompose", "follow", "kappa_angles", "ProblemResult", "PROBLEMS"],
    "joints": ["joints", "JointsResult"],
}


def test_the_package_reexports_the_same_api_from_its_subject_modules():
    import importlib
    import pickle

    assert de.__all__ == PUBLIC
    for module, names in SUBJECTS.items():
        m = importlib.import_module(f"dual_euler.{module}")
        for name in names:
            assert getattr(m, name) is getattr(de, name), (module, name)
    for name in PUBLIC:
        obj = getattr(de, name)
        if callable(obj):
            assert obj.__module__ == "dual_euler", name  # reprs and pickles say dual_euler.name
            assert pickle.loads(pickle.dumps(obj)) is obj
    assert de.ThreeC.inverse.__module__ == "dual_euler"
    res = de.euler_decomposition(np.eye(3), "ZXZ")
    again = pickle.loads(pickle.dumps(res))
    assert type(again) is de.EulerResult and again.status == res.status
    robot = de.ThreeC([[0.5, 1], [-0.5, 1], [0, 1]], limits=[{"angle": (0, 1)}, None, None])
    assert pickle.loads(pickle.dumps(robot)).description() == robot.description()
    # Pickles of earlier versions name these helpers in dual_euler itself.
    assert de._tolerances_from({"rank": 1e-6}) == de.Tolerances(rank=1e-6)
    assert de._three_c_from_description(robot.description()).description() == robot.description()
