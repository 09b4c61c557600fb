"""grasp.sim through the bindings: objects, rendering (in place), teacher, grasp check,
training sets, and the end-to-end experiment."""

import numpy as np
import pytest

import grasp

sim = pytest.importorskip("grasp.sim", reason="built without the simulator")


@pytest.fixture(scope="module")
def scene():
    s = sim.Scene()
    s.set_object(sim.builtin("mug"), 0.6, 0.02, 0.4)
    return s


def test_builtin_objects():
    names = sim.builtin_names()
    assert len(names) == 14 and len(sim.training_objects()) == 6 and len(sim.novel_objects()) == 8
    assert set(sim.SYMMETRY) == set(names)
    # the same symmetry the C ABI reports (and grasp demo scores with)
    assert sim.SYMMETRY["detergent"] == sim.builtin("detergent").symmetry == 2
    assert sim.SYMMETRY["coffee_can"] == 0 and sim.SYMMETRY["mug"] == 1
    mug = sim.builtin("mug")
    lo, hi = mug.bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-9) and hi[2] > 0.05
    assert mug.vertices.shape[1] == 3 and mug.triangles.shape == (mug.triangle_count, 3)
    assert {o.similar_to for o in sim.novel_objects()} >= {"", "mug"}
    with pytest.raises(grasp.InvalidArgumentError, match="mug"):
        sim.builtin("teapot")


def test_render_is_deterministic_and_owned(scene):
    a, b = sim.render(scene, seed=5), sim.render(scene, seed=5)
    h, w = scene.camera.height, scene.camera.width
    assert a.xyz.shape == (h, w, 3) and a.rgb.shape == (h, w, 3) and a.label.shape == (h, w)
    np.testing.assert_array_equal(a.xyz, b.xyz)
    assert (a.label == sim.LABEL_OBJECT).sum() > 500
    assert a.frame.xyz is a.xyz and np.shares_memory(a.frame.rgb, a.rgb)
    ideal = sim.render(scene, noise=None)
    assert np.isfinite(ideal.xyz).all(axis=2).mean() > np.isfinite(a.xyz).all(axis=2).mean()


def test_render_into_writes_the_given_arrays_in_place(scene):
    h, w = scene.camera.height, scene.camera.width
    big = np.zeros((h, w + 8, 3), np.float32)
    xyz = big[:, 4:4 + w]                      # a strided view: still written in place
    label = np.zeros((h, w), np.uint8)
    address = xyz.__array_interface__["data"][0]
    sim.render_into(scene, xyz, label=label, seed=5)
    ref = sim.render(scene, seed=5)
    assert xyz.__array_interface__["data"][0] == address
    np.testing.assert_array_equal(xyz, ref.xyz)
    np.testing.assert_array_equal(label, ref.label)
    assert (big[:, :4] == 0).all()             # nothing outside the view was touched
    with pytest.raises(TypeError, match="float32"):
        sim.render_into(scene, np.zeros((h, w, 3), np.float64))
    ro = np.zeros((h, w, 3), np.float32)
    ro.flags.writeable = False
    with pytest.raises(TypeError, match="read-only"):
        sim.render_into(scene, ro)


def test_teacher_poses_pass_the_grasp_check(scene):
    poses = sim.teach(scene, count=10, seed=2)
    assert poses.shape[1:] == (4, 4) and 0 < len(poses) <= 10
    for p in poses:
        assert sim.check_grasp(scene, p).ok
    far = poses[0].copy()
    far[:3, 3] += [0.0, 0.5, 0.0]
    check = sim.check_grasp(scene, far)
    assert not check and check.reason != sim.GraspFailure.NONE and check.message
    executed = sim.approach(scene, poses[0], standoff=0.005)
    assert executed is not None
    np.testing.assert_allclose(executed[:3, :3], poses[0][:3, :3])


def test_training_set_generation_and_cancellation():
    ds = grasp.Dataset()
    summary = sim.generate_training_set(ds, objects=[sim.builtin("mug"), sim.builtin("coffee_can")],
                                        views=4, demo_stride=2, demo_scale=0.05)
    assert ds.view_count == summary.views == 8 and ds.demonstration_count == summary.demonstrations > 0
    assert ds.class_names == ["mug", "coffee_can"]
    boom = RuntimeError("stop")

    def progress(stage, fraction):
        raise boom

    fresh = grasp.Dataset()
    with pytest.raises(RuntimeError) as e:
        sim.generate_training_set(fresh, views=4, progress=progress)
    assert e.value is boom and fresh.view_count == 0


def test_end_to_end_grasp_success_on_a_simulated_training_set():
    import grasp.eval as ge
    objs = [sim.builtin("mug"), sim.builtin("mouthwash")]
    ds = grasp.Dataset()
    sim.generate_training_set(ds, objects=objs, views=12, demo_stride=1, demo_scale=0.05)
    ctx = grasp.Context()
    ctx.train(ds, grasp.TrainOptions(grid_size=25))
    res = ge.grasp_success(ctx, objs + [sim.builtin("mug2")], rotations=2, progress=False)
    assert set(res.rates) == {"trained", "similar novel"}
    assert len(res.trials) == 6 and all(0 <= r <= 1 for r in res.rates.values())
    assert sum(res.failures.values()) == sum(not t["ok"] for t in res.trials)
    assert "81.66%" in res.to_markdown()
    if sim.HAVE_PHYSICS:  # judged in MuJoCo too by default: the agreement accounts for every trial
        assert set(res.physics_rates) == set(res.rates)
        for g, a in res.agreement.items():
            mine = [t for t in res.trials if t["group"] == g]
            assert sum(a.values()) == len(mine)
            assert a["both_hold"] + a["geometric_only"] == sum(t["ok"] for t in mine)
            assert a["both_hold"] + a["physics_only"] == sum(t["physics_ok"] for t in mine)
            c = res.closed_agreement[g]  # and the paper's verdict, closed
            assert sum(c.values()) == len(mine)
            assert c["both_hold"] + c["physics_only"] == sum(t["physics_closed"] for t in mine)
            assert res.physics_closed_rates[g] == sum(t["physics_closed"] for t in mine) / len(mine)
        assert all(t["physics_closed_reason"] in ("closed", "no_contact", "one_side", "pushed_over", "unstable",
                                                  "not executed") for t in res.trials)
        assert "physics closed" in res.to_markdown() and "agreement with held" in res.to_markdown()
        geometric = ge.grasp_success(ctx, objs, rotations=1, progress=False, judge="geometric")
        assert geometric.physics_rates is None and "physics_ok" not in geometric.trials[0]
        barrett = ge.grasp_success(ctx, objs, rotations=1, progress=False, physics_hand="barrett")
        assert set(barrett.physics_rates) == {"trained"} and len(barrett.trials) == 2
        # the plan and the check are the same; only MuJoCo's hand differs
        assert [t["ok"] for t in barrett.trials] == [t["ok"] for t in geometric.trials]
        with pytest.raises(grasp.InvalidArgumentError, match="hand_model"):
            ge.grasp_success(ctx, objs, rotations=1, progress=False, physics_hand="octopus")
        pieces = ge.grasp_success(ctx, objs, rotations=1, progress=False, physics_collision="decomposed")
        assert [t["ok"] for t in pieces.trials] == [t["ok"] for t in geometric.trials]
    else:
        assert res.physics_rates is None
        with pytest.raises(ValueError, match="without the physics judge"):
            ge.grasp_success(ctx, objs, rotations=1, progress=False, judge="physics")
    with pytest.raises(ValueError, match="judge"):
        ge.grasp_success(ctx, objs, rotations=1, progress=False, judge="dice")
    # With the fit check (grasp demo's default, and grasp.eval's) every oriented trial tried
    # the hand's fit; the grasps it moves are checked by the same hand. Without it none did.
    fitted = ge.grasp_success(ctx, objs, rotations=2, progress=False, judge="geometric")
    plain = ge.grasp_success(ctx, objs, rotations=2, progress=False, judge="geometric", fit_check=False)
    assert all(t["fit_tried"] > 0 for t in fitted.trials if t["class"] is not None)
    assert sum(t["fits"] for t in fitted.trials) >= 3
    assert all(t["fit_tried"] == 0 and not t["fits"] for t in plain.trials)
    pl = ge.placements(ctx, {o.name: o for o in objs}, trials=2, progress=False)
    assert pl.table.sum() + pl.failures == 4


def test_the_repository_ycb_folder_as_the_cli_reads_it():
    """grasp.sim.mesh_folder: the names, the stood-up drill and the masses of data/meshes/ycb;
    a name the folder lacks is refused listing those it has, and nothing is loaded."""
    ycb = str(grasp.datasets.data_dir() / "meshes" / "ycb")
    names = sim.mesh_folder_names(ycb)
    assert names[0] == "002_master_chef_can" and "035_power_drill" in names and names == sorted(names)
    drill, mug = sim.mesh_folder(ycb, ["035_power_drill", "025_mug"])
    assert (drill.name, mug.name) == ("035_power_drill", "025_mug")
    masses = dict(line.split(",") for line in (grasp.datasets.data_dir() / "meshes" / "ycb" / "masses.csv")
                  .read_text().splitlines() if line and not line.startswith(("#", "name,")))
    assert mug.mass == float(masses["025_mug"]) and drill.mass == float(masses["035_power_drill"])
    lo, hi = drill.bounds  # stood up: the scan lies on its side, the drill stands taller than wide
    assert lo[2] == pytest.approx(0.0, abs=1e-9) and hi[2] - lo[2] > 0.15
    with pytest.raises(grasp.InvalidArgumentError, match="no mesh \"teapot\" in .*there are: 002_master_chef_can"):
        sim.mesh_folder(ycb, ["025_mug", "teapot"])
    with pytest.raises(grasp.InvalidArgumentError, match="named twice"):
        sim.mesh_folder(ycb, ["025_mug", "025_mug"])
    with pytest.raises(grasp.GraspIOError, match="cannot read folder"):
        sim.mesh_folder_names("/nonexistent")


def test_leave_one_out_by_the_protocol_and_rotation_errors_by_its_symmetry_table():
    """grasp.eval.leave_one_out is the demo's experiment; rotation_errors without a symmetry
    mapping takes the protocol's table (the round can is symmetric, the mug is not) and its
    within-one-step shares agree with the document's."""
    import grasp.eval as ge
    objs = [sim.builtin("mug"), sim.builtin("coffee_can")]
    ds = grasp.Dataset()
    sim.generate_training_set(ds, objects=objs, views=12, demo_stride=1, demo_scale=0.05)
    doc = ge.leave_one_out(ds, seed=1, view_step_deg=30)
    assert doc["leave_one_out"]["classes"] == ["mug", "coffee_can"]
    assert "coffee_can" not in doc["rotation"]["errors_deg"] and len(doc["rotation"]["errors_deg"]["mug"]) == 12
    cv = ge.cross_validation(ds, None, grasp.Context(seed=1), progress=False)
    rot = ge.rotation_errors(cv)
    assert rot.classes["asymmetric"] == ["mug"] and rot.classes["symmetric"] == ["coffee_can"]
    assert rot.within_one_step["asymmetric"] == doc["rotation"]["asymmetric_within_one_step"]
    with pytest.raises(KeyError, match="no symmetry given"):
        ge.rotation_errors(cv, {"mug": 1})


def _bar_obj(path, kg):
    """A 30 x 5 x 10 cm box lying along x on z = 0, as an OBJ (outward-wound), of mass kg."""
    sx, sy, sz = 0.30, 0.05, 0.10
    corners = [(x * sx / 2, y * sy / 2, z) for x in (-1, 1) for y in (-1, 1) for z in (0.0, sz)]

    def i(x, y, z):
        return corners.index((x * sx / 2, y * sy / 2, z)) + 1
    faces = [(i(-1, -1, 0), i(-1, 1, 0), i(1, 1, 0)), (i(-1, -1, 0), i(1, 1, 0), i(1, -1, 0)),
             (i(-1, -1, sz), i(1, -1, sz), i(1, 1, sz)), (i(-1, -1, sz), i(1, 1, sz), i(-1, 1, sz)),
             (i(-1, -1, 0), i(1, -1, 0), i(1, -1, sz)), (i(-1, -1, 0), i(1, -1, sz), i(-1, -1, sz)),
             (i(-1, 1, 0), i(-1, 1, sz), i(1, 1, sz)), (i(-1, 1, 0), i(1, 1, sz), i(1, 1, 0)),
             (i(-1, -1, 0), i(-1, -1, sz), i(-1, 1, sz)), (i(-1, -1, 0), i(-1, 1, sz), i(-1, 1, 0)),
             (i(1, -1, 0), i(1, 1, 0), i(1, 1, sz)), (i(1, -1, 0), i(1, 1, sz), i(1, -1, sz))]
    path.write_text("".join("v %g %g %g\n" % c for c in corners) + "".join("f %d %d %d\n" % f for f in faces))
    return sim.load_mesh(str(path), "bar", mass=kg)


def test_the_check_weighs_the_object_when_the_hand_has_a_grip(tmp_path):
    sc = sim.Scene()
    sc.set_object(_bar_obj(tmp_path / "bar.obj", 1.0), x=0.6, y=0.0, theta=0.0)

    def top(offset):  # from above, closing along the base's y, `offset` along the bar
        pose = np.array([[-1.0, 0, 0, 0.6 + offset], [0, 1, 0, 0], [0, 0, -1, 0.4], [0, 0, 0, 1]])
        return sim.approach(sc, pose, sim.EXECUTE_STANDOFF)
    assert sim.Hand().grip_force == 0  # the paper's check by default: the weight is not weighed
    assert sim.check_grasp(sc, top(0.12)).ok
    hand = sim.Hand()
    hand.grip_force = 15.0
    centred, far = sim.check_grasp(sc, top(0.0), hand), sim.check_grasp(sc, top(0.12), hand)
    assert centred.ok and abs(centred.mass - 1.0) < 1e-12 and centred.load_share < 0.2
    assert np.allclose(centred.centre_of_mass, [0.6, 0.0, 0.05])
    assert far.reason == sim.GraspFailure.TURNS and far.load_share > 1, far
    assert abs(far.torque - 1.0 * (9.81 + hand.lift_accel) * 0.12) < 0.02 and 0.4 < far.torque_capacity < 0.7
    hand.grip_force = -1.0
    with pytest.raises(grasp.InvalidArgumentError, match="grip_force"):
        sim.check_grasp(sc, top(0.0), hand)


def test_the_centre_of_mass_of_what_the_camera_sees(tmp_path):
    sc = sim.Scene()
    sc.set_object(_bar_obj(tmp_path / "bar.obj", 0.0), x=0.6, y=0.1, theta=0.0)
    assert np.allclose(sc.centre_of_mass, [0.6, 0.1, 0.05])
    assert abs(sc.enclosed_volume - 0.0015) < 1e-8 and abs(sc.object_mass() - 0.6) < 1e-6  # 400 kg/m³
    # The estimate takes the object as deep as it is wide (a bar side-on is not): a round can.
    sc.set_object(sim.builtin("coffee_can"), x=0.6, y=0.1, theta=0.0)
    frame = sim.render(sc, seed=3)
    clicked, _ = sim.grasp_point(frame.xyz, frame.label)
    points = np.asarray(grasp.Context().preprocess(frame.frame, grasp_point=clicked).points)
    camera = sc.camera.pose[:3, 3]
    estimate = grasp.estimate_centre_of_mass(points, camera)
    assert np.hypot(*(estimate - sc.centre_of_mass)[:2]) < 0.03, estimate
    assert np.allclose(grasp.estimate_centre_of_mass(points), points.mean(axis=0), atol=1e-6)
    with pytest.raises(grasp.InvalidArgumentError):
        grasp.estimate_centre_of_mass(np.zeros((0, 3), np.float32))
    with pytest.raises(grasp.InvalidArgumentError):
        grasp.estimate_centre_of_mass(points, camera, depth_share=-1)


def test_a_runner_can_prefer_grips_through_the_centre_of_mass(trained):
    """TrialRunner(prefer_centred=N): of the first N demonstrations that fit, layer 3 takes the
    one nearest the estimated centre of mass (grasp demo --prefer-centred); refused out of range
    or without the fit check, which it chooses among."""
    can = sim.builtin("coffee_can")
    doc, trials = sim.TrialRunner(trained, prefer_centred=4).grasp_trials([can], rotations=2)
    assert doc["trials"] == 2 and len(trials) == 2
    with pytest.raises(grasp.InvalidArgumentError):
        sim.TrialRunner(trained, prefer_centred=33)
    with pytest.raises(grasp.InvalidArgumentError):
        sim.TrialRunner(trained, prefer_centred=4, fit_check=False)
