"""grasp.sim.PhysicsJudge / physics_trial: grasp trials in MuJoCo from Python (the C++ core of
libgrasp_physics). Skipped only when grasp was built without the physics judge."""

import numpy as np
import pytest

import grasp

sim = pytest.importorskip("grasp.sim")
pytestmark = pytest.mark.skipif(not getattr(sim, "HAVE_PHYSICS", False),
                                reason="grasp was built without the physics judge (MuJoCo, libmujoco-dev, not found)")


def side_pose(x, y, z):
    """The hand coming in along +x (tool z), closing along the base's y, palm face at x."""
    return np.array([[0.0, 0, 1, x], [0, 1, 0, y], [-1, 0, 0, z], [0, 0, 0, 1]])


def scene_with(obj):
    sc = sim.Scene()
    sc.set_object(obj, x=0.6, y=0.0, theta=0.0)
    return sc


def test_a_bottle_squarely_between_the_jaws_is_held_the_same_every_time():
    sc = scene_with(sim.builtin("plastic_bottle"))  # 6.8 cm across, 22.7 cm tall
    pose = side_pose(0.6 - 0.034 - 0.01, 0.0, 0.10)
    judge = sim.PhysicsJudge()
    r = judge.trial(sc, pose)
    assert r["held"] and r["reason"] == "ok", r
    assert r["closed"] and r["closed_reason"] == "closed", r
    assert r["touched"] == "object" and r["rise"] > 0.08 and r["slip"] < 0.02
    assert r["approach_push"] < 0.001 and r["approach_load"] < 1.0 and r["tilt"] < r["tipping_angle"]
    assert abs(r["opening"] - 0.068) < 0.01
    assert r["mass"] > 0
    assert judge.trial(sc, pose) == r
    assert sim.physics_trial(sc, pose) == r  # a judge of its own: the same trial
    rec = judge.record(sc, pose, interval=0.05)
    states = rec.pop("states")
    assert rec == r  # the same trial, recorded
    assert states[0]["phase"] == "approach" and states[-1]["phase"] == "hold"
    assert [s["t"] for s in states] == sorted(s["t"] for s in states)
    assert abs(states[-1]["object_pose"][2, 3] - states[0]["object_pose"][2, 3] - r["rise"]) < 0.01
    lifted = sc.copy()
    lifted.set_object_pose(sc.object, states[-1]["object_pose"])
    assert np.allclose(lifted.object_pose, states[-1]["object_pose"])
    assert (sim.render(lifted).label == sim.LABEL_OBJECT).sum() > 0


def test_closing_on_air_beside_it_fails_and_a_weak_grip_drops_it():
    sc = scene_with(sim.builtin("plastic_bottle"))
    r = sim.physics_trial(sc, side_pose(0.6 - 0.034 - 0.01, 0.25, 0.10))
    assert not r["held"] and r["reason"] == "no_contact" and not r["touched"], r
    assert not r["closed"] and r["closed_reason"] == "no_contact", r
    # The options of the trial are the C ABI's: a lower pad friction is a weaker grip.
    slippery = sim.PhysicsJudge(pad_friction=0.05, grip_force=5).trial(sc, side_pose(0.6 - 0.034 - 0.01, 0.0, 0.10))
    assert slippery["reason"] in ("dropped", "slipped") and slippery["closed"], slippery
    with pytest.raises(grasp.InvalidArgumentError, match="contact_force"):
        sim.PhysicsJudge(contact_force=0)
    weak = sim.PhysicsJudge(grip_force=0.3).trial(sc, side_pose(0.6 - 0.034 - 0.01, 0.0, 0.10))
    assert weak["reason"] in ("dropped", "slipped"), weak


def test_an_objects_own_mass_is_simulated_and_too_heavy_is_not_held(tmp_path):
    bottle = sim.builtin("plastic_bottle")
    assert bottle.mass == 0  # not known: the density's
    heavy = bottle.with_mass(4.0)  # 39 N against the pads' 2 x 1.0 x 15 N
    assert heavy.mass == 4.0 and bottle.mass == 0 and heavy.triangle_count == bottle.triangle_count
    pose = side_pose(0.6 - 0.034 - 0.01, 0.0, 0.10)
    judge = sim.PhysicsJudge()
    assert judge.trial(scene_with(bottle), pose)["held"]
    r = judge.trial(scene_with(heavy), pose)
    assert r["mass"] == 4.0 and r["reason"] in ("dropped", "slipped"), r
    with pytest.raises(grasp.InvalidArgumentError, match="mass"):
        bottle.with_mass(-1.0)
    mesh = tmp_path / "bottle.obj"
    v, t = bottle.vertices, bottle.triangles
    mesh.write_text("".join(f"v {a} {b} {c}\n" for a, b, c in v) + "".join(f"f {a+1} {b+1} {c+1}\n" for a, b, c in t))
    assert sim.load_mesh(str(mesh), "bottle", mass=0.25).mass == 0.25


def test_bad_input_is_refused_with_the_cause(tmp_path):
    judge = sim.PhysicsJudge()
    sc = scene_with(sim.builtin("plastic_bottle"))
    skew = side_pose(0.55, 0.0, 0.1)
    skew[0, 0] = 2.0
    with pytest.raises(grasp.InvalidArgumentError, match="pose"):
        judge.trial(sc, skew)
    with pytest.raises(grasp.NoObjectError):
        judge.trial(sim.Scene(), side_pose(0.55, 0.0, 0.1))
    with pytest.raises(grasp.InvalidArgumentError, match="grip_force"):
        sim.PhysicsJudge(grip_force=-1.0)
    # A cube whose faces are wound clockwise seen from outside: inverted normals.
    cube = tmp_path / "inverted.obj"
    v = [(x, y, z) for z in (0, 0.1) for y in (-0.03, 0.03) for x in (-0.03, 0.03)]
    faces = [(1, 2, 3), (2, 4, 3), (5, 7, 6), (6, 7, 8), (1, 5, 2), (2, 5, 6),
             (3, 4, 7), (4, 8, 7), (1, 3, 5), (3, 7, 5), (2, 6, 4), (4, 6, 8)]
    cube.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in v) + "".join(f"f {a} {b} {c}\n" for a, b, c in faces))
    inverted = scene_with(sim.load_mesh(str(cube), "inverted"))
    with pytest.raises(grasp.InvalidArgumentError, match="inverted normals"):
        judge.trial(inverted, side_pose(0.55, 0.0, 0.05))


def test_the_model_as_mjcf():
    xml = sim.PhysicsJudge().mjcf(scene_with(sim.builtin("mug")))
    assert xml.startswith('<mujoco model="grasp_trial">') and 'name="f2_close"' in xml


def test_the_teachers_physics_filter_keeps_only_what_holds_on_any_thread_count():
    sc = scene_with(sim.builtin("plastic_bottle"))
    f = sim.PhysicsFilter()
    poses = sim.teach(sc, count=5, demo_filter=f, certain_load=0)  # every pose tried in MuJoCo
    assert 0 < len(poses) <= 5 and f.held == len(poses) and len(poses) <= f.trials <= 15
    judge = sim.PhysicsJudge()
    assert all(judge.trial(sc, p)["held"] for p in poses)
    demos = []
    for threads in (1, 2):
        ds = grasp.Dataset()
        sim.generate_training_set(ds, objects=[sim.builtin("plastic_bottle")], views=4, demo_stride=1,
                                  demo_scale=0.02, threads=threads, demo_filter=sim.PhysicsFilter(), certain_load=0)
        demos.append(ds.demonstration_poses())
    assert len(demos[0]) > 0 and np.array_equal(demos[0], demos[1])
    with pytest.raises(ZeroDivisionError):  # the filter's error ends the teaching, re-raised
        sim.teach(sc, count=2, demo_filter=lambda scene, pose: 1 / 0, certain_load=0)
    assert len(sim.teach(sc, count=3, demo_filter=lambda scene, pose: False, certain_load=0)) == 0


def test_the_teacher_asks_its_filter_only_what_the_weight_rule_cannot_decide():
    # The bottle gripped across its middle: the rule decides every grip, no filter call.
    calls = []
    def refuse(scene, pose):
        calls.append(1)
        return False
    bottle = scene_with(sim.builtin("plastic_bottle"))
    assert sim.DEMO_FILTER_CERTAIN_LOAD == 0.1
    assert len(sim.teach(bottle, count=10, demo_filter=refuse)) == 10 and not calls
    # The drill's handle grips are the filter's to decide, at most demo_filter_calls of them.
    drill = scene_with(sim.builtin("drill"))
    assert len(sim.teach(drill, count=10, demo_filter=refuse, demo_filter_calls=4)) == 0 and len(calls) == 4
    with pytest.raises(grasp.InvalidArgumentError, match="certain_load"):
        sim.teach(drill, count=1, demo_filter=refuse, certain_load=1.0)


def test_a_decomposed_object_is_the_same_object_in_pieces():
    sc = scene_with(sim.builtin("mug"))
    whole, pieces = sim.PhysicsJudge(), sim.PhysicsJudge(collision="decomposed", collision_parts=12)
    assert "object_part" not in whole.mjcf(sc) and "object_part11" in pieces.mjcf(sc)
    pose = side_pose(0.6 - 0.045 - 0.01, 0.0, 0.05)
    a, b = whole.trial(sc, pose), pieces.trial(sc, pose)
    assert abs(a["mass"] - b["mass"]) < 1e-12
    with pytest.raises(grasp.InvalidArgumentError, match="collision"):
        sim.PhysicsJudge(collision="voxels")


def test_the_barrett_is_spread_for_a_thin_bottle_its_plan_says_is_thin():
    # At spread 0 the fingertips meet with the proximal links 8.0 cm apart: a thinner object
    # seen less than 6.5 cm deep is gripped spread 0.8 rad; unknown (0), wider or deeper keeps
    # the judge's spread.
    assert sim.barrett_spread(0.064, 0.064) == 0.8
    assert sim.barrett_spread(0.0, 0.05) == 0.0 and sim.barrett_spread(0.081, 0.05, spread=0.3) == 0.3
    assert sim.barrett_spread(0.064, 0.12) == 0.0
    with pytest.raises(grasp.InvalidArgumentError, match="width"):
        sim.barrett_spread(-0.01, 0.05)
    sc = scene_with(sim.builtin("plastic_bottle"))  # 6.8 cm across, 22.7 cm tall
    pose = side_pose(0.6 - 0.034 - 0.01, 0.0, 0.114)
    judge = sim.PhysicsJudge(hand_model="barrett")
    plain = judge.trial(sc, pose)
    assert not plain["held"] and plain["reason"] == "no_contact", plain
    assert judge.trial(sc, pose, width=0.068) == plain  # its depth not known
    assert judge.trial(sc, pose, width=0.068, depth=0.12) == plain  # deep: not spread
    planned = judge.trial(sc, pose, width=0.068, depth=0.05)
    assert planned["held"] and planned["closed"], planned
    with pytest.raises(grasp.InvalidArgumentError, match="depth"):
        judge.trial(sc, pose, width=0.068, depth=float("nan"))
