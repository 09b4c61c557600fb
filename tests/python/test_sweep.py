"""grasp.sweep: configurations checked before any run, the same numbers whoever runs them
(sequentially, a process pool, a Dask LocalCluster of 2 worker processes), resumption, and a
worker killed mid-sweep losing no run."""

import concurrent.futures
import json
import os
import signal
from pathlib import Path

import pytest

import grasp
import grasp.sweep as sweep

distributed = pytest.importorskip("distributed")
pytestmark = pytest.mark.skipif(not grasp.HAVE_SIM, reason="grasp was built without the simulator")

YCB = grasp.datasets.data_dir() / "meshes" / "ycb"
CAPTURES = grasp.datasets.data_dir() / "captures" / "realsense_tabletop"

# Four small runs: two seeds × two camera heights.
SMALL = {"base": {"objects": ["mug", "coffee_can", "drill"], "views": 6, "demo_stride": 3, "demo_scale": 0.1,
                  "camera": {"preset": "bumblebee2_head", "pitch": 45}, "experiments": ["classification"]},
         "grid": {"camera.height": [0.6, 0.8], "seed": [1, 2]}}


def metrics(rows):
    return {r["id"]: (r["classification_accuracy"],) for r in rows.to_dict("records")}


@pytest.fixture(scope="module")
def sequential(tmp_path_factory):
    out = tmp_path_factory.mktemp("sequential")
    return out, sweep.run_sweep(SMALL, out, progress=False)


@pytest.fixture(scope="module")
def cluster():
    with sweep.local_cluster(2) as c, distributed.Client(c) as client:
        yield c, client


@pytest.mark.parametrize("bad, says", [
    ({"base": {"veiws": 6}}, "run 1: unknown key 'veiws'"),
    ({"base": {"objects": ["mug", "teapot"]}}, "'objects' names 'teapot'"),
    ({"grid": {"camera.hieght": [0.5]}}, "unknown key 'camera.hieght'"),
    ({"grid": {"camera.height": [0.5]}}, "'camera.height' and 'camera.pitch' go together"),
    ({"base": {"camera": {"height": 9, "pitch": 45}}}, "'camera.height' must be a number in"),
    ({"base": {"svm": {"degree": 3}}}, "unknown key 'svm.degree'"),
    ({"base": {"experiments": ["accuracy"]}}, "'experiments' names 'accuracy'"),
    ({"base": {"views": 0}}, "'views' must be an integer in [1, 3600]"),
    ({"base": {"views": 10 ** 30}}, "'views' must be an integer in [1, 3600]"),
    ({"base": {"seed": 10 ** 30}}, "'seed' must be an integer in [0, 18446744073709551615]"),
    ({"base": {"rotations": 10 ** 30}}, "'rotations' must be an integer in [1, 3600]"),
    ({"base": {"grid_size": 10 ** 30}}, "'grid_size' must be an integer in [1, 256]"),
    ({"base": {"demo_scale": 1e30}}, "'demo_scale' must be a number in (0, 100.0]"),
    ({"grid": {"seed": list(range(1000)), "views": list(range(1, 1001))}}, "the grid makes 1,000,000 runs"),
    ({"grid": {f"svm.k{i}": list(range(100)) for i in range(30)}}, "the grid makes 1,000,000,000,000"),
    ({"grid": {"seed": [1, 1]}}, "run 2 repeats an earlier run"),
    ({"base": {}, "grd": {}}, "unknown key 'grd' in the sweep"),
    ({"base": {"experiments": ["real_captures"], "captures": "/nonexistent"}}, "'captures' must be a folder"),
    ({"base": {"mesh_dir": "/nonexistent"}}, "'mesh_dir' must be a folder of meshes"),
    ({"base": {"mesh_dir": str(YCB), "objects": ["025_mug", "mug"]}}, "'objects' names 'mug', not a mesh of"),
    ({"base": {"objects": ["mug", "mug"]}}, "'objects' names an object twice"),
    ({"base": {"camera": {"like": "/nonexistent"}}}, "'camera.like' must be a capture"),
    ({"base": {"noise": "sunny"}}, "'noise': "),
    ({"grid": {"noise.sigma": [0.1]}}, "unknown key 'noise.sigma'"),
    ({"grid": {"noise.dropout": [2.0]}}, "'noise': "),
    ({"grid": {"objects.mug": [1]}}, "only camera.*, noise.*, svm.*, preprocess.* keys have fields"),
    ({"base": {"fit_check": "yes"}}, "'fit_check' must be true or false"),
    ({"grid": {"preprocess.iqr_stepp": [2.0]}}, "unknown key 'preprocess.iqr_stepp'"),
    ({"grid": {"preprocess.iqr_step": [-1.0]}}, "the training options: "),
    ({"base": {"grid_size": 0}}, "'grid_size' must be an integer in [1, 256]"),
    ({"base": {"skip_unusable_views": True}}, "'skip_unusable_views' is for the experiments that train"),
    ({"base": {"skip_unusable_views": "yes", "experiments": ["real_captures"]}},
     "'skip_unusable_views' must be true or false"),
])
def test_a_bad_configuration_is_refused_before_any_run_naming_the_key(tmp_path, bad, says):
    with pytest.raises(sweep.SweepError) as e:
        sweep.run_sweep(bad, tmp_path / "out", progress=False)
    assert says in str(e.value)
    assert not (tmp_path / "out").exists()


def test_a_sweep_from_yaml_and_the_order_of_its_runs(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("base: {views: 6}\ngrid: {seed: [3, 4], views: [5, 6]}\n")
    runs = sweep.expand(f)
    assert [(r["seed"], r["views"]) for r in runs] == [(3, 5), (3, 6), (4, 5), (4, 6)]
    assert runs[0]["experiments"] == ["classification"]


def test_a_local_cluster_and_a_process_pool_give_the_sequential_numbers(sequential, cluster, tmp_path):
    _, seq = sequential
    assert len(seq) == 4 and seq["classification_accuracy"].notna().all()
    _, client = cluster
    dask_rows = sweep.run_sweep(SMALL, tmp_path / "dask", client, progress=False)
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        pool_rows = sweep.run_sweep(SMALL, tmp_path / "pool", pool, progress=False)
    assert metrics(dask_rows) == metrics(seq) == metrics(pool_rows)
    hosts = {json.loads(line)["host"] for line in (tmp_path / "dask" / "results.jsonl").read_text().splitlines()}
    assert os.getpid() not in {int(h.split(":")[1]) for h in hosts}  # the workers ran them


def test_a_finished_sweep_resumes_without_computing(sequential):
    out, seq = sequential
    computed = []
    again = sweep.run_sweep(SMALL, out, progress=False, on_result=computed.append)
    assert computed == [] and metrics(again) == metrics(seq)
    # One run's file gone (a crash before it was written): only it is computed again.
    first = sorted((out / "runs").glob("*.json"))[0]
    first.unlink()
    sweep.run_sweep(SMALL, out, progress=False, on_result=computed.append)
    assert [r["id"] + ".json" for r in computed] == [first.name]


def test_a_worker_killed_mid_sweep_loses_no_run(sequential, cluster, tmp_path):
    _, seq = sequential
    c, client = cluster
    killed = []

    def kill_a_worker(record):
        if not killed:  # after the first finished run, a worker running one dies (its nanny restarts it)
            busy = sorted(w for w, tasks in client.processing().items() if tasks)
            assert busy, "no worker had a run left to lose"
            pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
            killed.append(pid)
            os.kill(pid, signal.SIGKILL)

    rows = sweep.run_sweep(SMALL, tmp_path / "killed", client, progress=False, on_result=kill_a_worker)
    assert killed and metrics(rows) == metrics(seq)
    assert len(list((tmp_path / "killed" / "runs").glob("*.json"))) == 4


def test_plot_of_a_metric_against_swept_parameters(sequential):
    import grasp.plot as plot
    _, seq = sequential
    fig = plot.sweep(seq, "classification_accuracy", "camera.height", hue="seed")
    assert len(fig.axes[0].lines) == 2 and len(plot.to_png(fig)) > 1000
    with pytest.raises(KeyError, match="no column 'camera.pitchh'"):
        plot.sweep(seq, "classification_accuracy", "camera.pitchh")
    two = plot.sweep(seq, "classification_accuracy,seconds", "camera.height", logx=True)
    assert len(two.axes[0].lines) == 2 and two.axes[0].get_xscale() == "log"
    assert [t.get_text() for t in two.axes[0].get_legend().get_texts()] == ["classification accuracy", "seconds"]


def test_the_command_line_refuses_a_bad_sweep_and_draws_a_finished_one(sequential, tmp_path):
    import subprocess
    import sys
    out, _ = sequential
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"base": {"veiws": 3}}))
    r = subprocess.run([sys.executable, "-m", "grasp.sweep", str(bad), "--out", str(tmp_path / "o"), "--local", "2"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "unknown key 'veiws'" in r.stderr and not (tmp_path / "o").exists()
    good = tmp_path / "small.json"
    good.write_text(json.dumps(SMALL))
    png = tmp_path / "acc.png"
    before = {f.name: f.stat().st_mtime_ns for f in (out / "runs").iterdir()}
    r = subprocess.run([sys.executable, "-m", "grasp.sweep", str(good), "--out", str(out), "--no-progress",
                        "--plot", str(png), "classification_accuracy", "camera.height", "seed"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "4 runs in" in r.stdout and png.stat().st_size > 1000
    assert {f.name: f.stat().st_mtime_ns for f in (out / "runs").iterdir()} == before  # resumed: none recomputed
    r = subprocess.run([sys.executable, "-m", "grasp.sweep", str(good), "--out", str(out), "--no-progress",
                        "--plot", str(png), "accuracy", "camera.height"], capture_output=True, text=True)
    assert r.returncode == 2 and "no column 'accuracy'" in r.stderr
    # A parameter column is checked before any run (here: before any cluster would start).
    r = subprocess.run([sys.executable, "-m", "grasp.sweep", str(good), "--out", str(tmp_path / "p"), "--local", "2",
                        "--plot", str(png), "classification_accuracy", "camera.hieght"], capture_output=True, text=True)
    assert r.returncode == 2 and "no configuration column 'camera.hieght'" in r.stderr
    assert not (tmp_path / "p").exists()
    yml = tmp_path / "broken.yaml"
    yml.write_text("base: {views: [1, 2\n")
    r = subprocess.run([sys.executable, "-m", "grasp.sweep", str(yml), "--out", str(tmp_path / "q")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "not YAML" in r.stderr and "Traceback" not in r.stderr


def test_mesh_objects_a_camera_like_a_capture_and_a_noise_model_are_what_a_run_simulates():
    """A run with YCB meshes, a camera like a RealSense capture and a noise field set simulates
    with them: the defaults it resolves are in its configuration, its frames are those of the
    same simulation written out by hand (and another noise gives other frames), its numbers
    are those of that dataset, and a process loads a mesh once."""
    import numpy as np
    import grasp.eval
    import grasp.sim as sim
    spec = {"base": {"mesh_dir": str(YCB), "objects": ["025_mug", "004_sugar_box"], "views": 4, "demo_scale": 0.05,
                     "camera": {"like": str(CAPTURES / "blue_mug")}, "noise.sigma_disparity": 0.3,
                     "experiments": ["classification"], "folds": 2}}
    config, = sweep.expand(spec)
    assert config["camera"]["preset"] == "realsense_d435"
    # Relative paths are resolved where the sweep is read (a worker's working directory differs).
    here = os.getcwd()
    try:
        os.chdir(YCB.parent)
        relative, = sweep.expand({"base": dict(spec["base"], mesh_dir="ycb")})
    finally:
        os.chdir(here)
    assert relative == config and sweep.run_id(relative) == sweep.run_id(config)
    assert config["noise"] == {"preset": "active_stereo", "sigma_disparity": 0.3}
    noise = sim.noise_preset("active_stereo")
    noise.sigma_disparity = 0.3
    with grasp.Camera.open("camera_files", {"path": str(CAPTURES / "blue_mug")}) as cam:
        camera = sim.camera_like(cam.capture(), base=sim.camera_preset("realsense_d435"))
    by_hand = grasp.Dataset()
    sim.generate_training_set(by_hand, sim.mesh_folder(str(YCB), ["025_mug", "004_sugar_box"]), views=4,
                              demo_scale=0.05, camera=camera, noise=noise, seed=1, threads=1)
    assert abs(camera.fx - 616.28) < 0.1  # the capture's focal length, not the preset's 615

    def frames(ds):
        return [ds.view(i).frame.xyz for i in range(ds.view_count)]

    swept = sweep.simulate(config)[0]
    assert swept.view_count == by_hand.view_count == 8 and swept.camera.fx == camera.fx
    assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(frames(swept), frames(by_hand)))
    calm, = sweep.expand({"base": dict(spec["base"], **{"noise.sigma_disparity": 0.0})})
    assert not all(np.array_equal(a, b, equal_nan=True) for a, b in zip(frames(sweep.simulate(calm)[0]), frames(swept)))
    record = sweep.run(config)
    cv = grasp.eval.cross_validation(by_hand, grasp.TrainOptions(), grasp.Context(seed=1), folds=2, progress=False)
    assert record["metrics"]["classification_accuracy"] == cv.accuracy
    sweep._mesh.cache_clear()
    sweep.run(config)
    sweep.run(config)
    assert sweep._mesh.cache_info().misses == 2 and sweep._mesh.cache_info().hits == 2


def test_the_dask_settings_reach_the_workers_and_a_configuration_file(cluster, tmp_path):
    """local_cluster's workers run with DASK_CONFIG; --dask-config prints a file Dask reads the
    same settings from (as dask-worker on another machine would)."""
    import subprocess
    import sys
    _, client = cluster
    import dask
    keys = list(sweep.DASK_CONFIG)
    seen = client.run(lambda: {k: dask.config.get(k) for k in keys})
    assert len(seen) == 2 and all(v == sweep.DASK_CONFIG for v in seen.values())
    # glibc reads its settings from the environment the nanny gives the worker process.
    env = client.run(lambda: {k: os.environ.get(k) for k in ("MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_")})
    assert all(v == {"MALLOC_TRIM_THRESHOLD_": str(128 << 20), "MALLOC_MMAP_THRESHOLD_": str(32 << 20)}
               for v in env.values())
    printed = subprocess.run([sys.executable, "-m", "grasp.sweep", "--dask-config"], capture_output=True, text=True,
                             check=True, env=dict(os.environ)).stdout
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "grasp.yaml").write_text(printed)
    code = ("import dask, distributed, json; print(json.dumps({k: dask.config.get(k, None) for k in %r}))" % keys)
    # HOME elsewhere: only this file can set them (not a ~/.config/dask/grasp.yaml of this machine).
    env = dict(os.environ, HOME=str(tmp_path / "home"))
    env.pop("DASK_CONFIG", None)
    without = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env).stdout
    got = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=dict(env, DASK_CONFIG=str(tmp_path / "conf"))).stdout
    assert json.loads(got) == sweep.DASK_CONFIG and json.loads(without) != sweep.DASK_CONFIG


def test_a_run_that_raises_is_reported_once_and_the_others_finish(cluster, tmp_path):
    """A camera 5 cm above the table sees no table: that run raises; on Dask it is not run again
    (only a lost worker's task is), the other runs finish and are written, and the failure is
    in failures.jsonl with its configuration and error."""
    _, client = cluster
    spec = {"base": {"objects": ["box"], "views": 4, "demo_scale": 0.02, "camera": {"pitch": 45},
                     "experiments": ["classification"], "folds": 2},
            "grid": {"camera.height": [0.05, 0.7]}}
    seen = []
    with pytest.raises(sweep.SweepError, match=r"1 of 2 runs failed: .*no support plane"):
        sweep.run_sweep(spec, tmp_path / "out", client, progress=False, on_result=seen.append)
    assert [r["config"]["camera"]["height"] for r in seen] == [0.7]
    failures = [json.loads(line) for line in (tmp_path / "out" / "failures.jsonl").read_text().splitlines()]
    assert len(failures) == 1 and failures[0]["config"]["camera"]["height"] == 0.05
    assert failures[0]["error"].startswith("NoObjectError: ")
    results = (tmp_path / "out" / "results.jsonl").read_text().splitlines()
    assert len(results) == 1
    # Dask ran the failing task once: one execution on a worker, one error at the scheduler.
    story = [t[:4] for t in client.story(failures[0]["task"])]
    assert sum(t[3] == "executing" for t in story) == 1, story
    assert sum(t[0] == "scheduler" and t[3] == "erred" for t in story) == 1, story


def test_the_local_cluster_listens_on_loopback_only(cluster):
    """Scheduler, nannies, workers and their HTTP endpoints: every listening socket of the
    cluster's processes is on 127.0.0.1."""
    import psutil
    me = psutil.Process()
    listening = [(p.pid, c.laddr) for p in [me] + me.children(recursive=True)
                 for c in p.connections(kind="inet") if c.status == psutil.CONN_LISTEN]
    assert len(listening) >= 5, listening  # scheduler + HTTP, 2 workers + HTTP, nannies
    assert all(addr.ip == "127.0.0.1" for _, addr in listening), listening


def test_training_options_of_a_run_are_those_it_trains_with():
    """grid_size and preprocess.* reach training: the run's accuracy is that of the same
    training written by hand."""
    import grasp.eval
    import grasp.sim as sim
    spec = {"base": {"objects": ["mug", "box"], "views": 4, "demo_scale": 0.05, "grid_size": 25,
                     "preprocess.iqr_step": 2.0, "experiments": ["classification"], "folds": 2, "seed": 3}}
    config, = sweep.expand(spec)
    options = grasp.TrainOptions()
    options.grid_size = 25
    options.preprocess.iqr_step = 2.0
    ds = grasp.Dataset()
    sim.generate_training_set(ds, [sim.builtin("mug"), sim.builtin("box")], views=4, demo_scale=0.05, seed=3,
                              threads=1)
    cv = grasp.eval.cross_validation(ds, options, grasp.Context(seed=3), folds=2, progress=False)
    assert sweep.run(config)["metrics"]["classification_accuracy"] == cv.accuracy
    made = sweep._train_options(config)
    assert made.grid_size == 25 and made.preprocess.iqr_step == 2.0 and made.svm.select == options.svm.select


def test_a_sweep_on_dask_scheduler_and_dask_worker_processes_as_the_readme_starts_them(sequential, tmp_path):
    """docs/sweeps.md's several-machines recipe on this one, on loopback: dask-scheduler and
    dask-worker (2 processes of 1 thread) started with DASK_CONFIG pointing at the printed
    settings, `python -m grasp.sweep --scheduler`: the sequential numbers, computed by those
    workers, with the malloc settings in their environment. Both processes are stopped."""
    import subprocess
    import sys
    import time
    (tmp_path / "conf").mkdir()
    printed = subprocess.run([sys.executable, "-m", "grasp.sweep", "--dask-config"], capture_output=True, text=True,
                             check=True).stdout
    (tmp_path / "conf" / "grasp.yaml").write_text(printed)
    env = dict(os.environ, DASK_CONFIG=str(tmp_path / "conf"))
    sched_file = tmp_path / "scheduler.json"
    # The console scripts' own modules, run by this interpreter (the one that imports grasp).
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--dashboard-address", "127.0.0.1:0", "--scheduler-file",
                                  str(sched_file)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = None
    try:
        deadline = time.time() + 60
        while not sched_file.exists() and time.time() < deadline:
            time.sleep(0.2)
        assert sched_file.exists(), "dask-scheduler did not start"
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file",
                                   str(sched_file), "--nworkers", "2", "--nthreads", "1", "--host", "127.0.0.1",
                                   "--dashboard-address", "127.0.0.1:0"], env=env, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        with distributed.Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
            env_seen = client.run(lambda: os.environ.get("MALLOC_MMAP_THRESHOLD_"))
            pids = client.run(os.getpid)
        assert list(env_seen.values()) == [str(32 << 20)] * 2
        spec = tmp_path / "small.json"
        spec.write_text(json.dumps(SMALL))
        r = subprocess.run([sys.executable, "-m", "grasp.sweep", str(spec), "--out", str(tmp_path / "out"),
                            "--scheduler", address, "--no-progress"], capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr[-2000:]
        records = [json.loads(line) for line in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
        _, seq = sequential
        assert {x["id"]: (x["metrics"]["classification_accuracy"],) for x in records} == metrics(seq)
        assert {int(x["host"].split(":")[1]) for x in records} <= set(pids.values())
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.terminate()
        for p in (worker, scheduler):
            if p is not None:
                try:
                    p.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


def test_a_grasp_success_run_judged_in_physics_reports_both_verdicts():
    """With judge "physics", a run's metrics hold MuJoCo's two verdicts — closed (the paper's
    criterion) and held — each the share of the run's trials grasp.eval.grasp_success counts."""
    import grasp.sim as sim
    if not getattr(sim, "HAVE_PHYSICS", False):
        pytest.skip("grasp was built without the physics judge (MuJoCo, libmujoco-dev, not found)")
    spec = {"base": {"objects": ["mug", "coffee_can"], "views": 6, "demo_stride": 3, "demo_scale": 0.1,
                     "experiments": ["grasp_success"], "rotations": 2, "judge": "physics", "seed": 2}}
    config, = sweep.expand(spec)
    m = sweep.run(config)["metrics"]
    # The same experiment written by hand: the run's simulation, model and trials.
    import grasp.eval as ev
    dataset, objects, camera, noise, _ = sweep.simulate(config)
    context = grasp.Context(seed=2)
    context.train(dataset, sweep._train_options(config))
    scene = sim.Scene()
    scene.camera = camera
    g = ev.grasp_success(context, objects, rotations=2, seed=2, progress=False, judge="physics", scene=scene,
                         noise=noise, fit_check=True)
    assert m["grasp_success_physics"] == sum(t["physics_ok"] for t in g.trials) / len(g.trials) == g.physics_rates["trained"]
    assert m["grasp_success_physics_closed"] == g.physics_closed_rates["trained"]


@pytest.mark.parametrize("name, text, says", [
    # 1 KB: nine levels of ten aliases each expand to 10^9 values; never expanded here.
    ("bomb.yaml", "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join(["*" + chr(97 + i)] * 10) + "]\n" for i in range(8)),
     "holds more than 100000 values once its aliases are expanded"),
    ("twice.yaml", "base: {views: 6}\nbase: {views: 7}\n", "key 'base' appears twice"),
    ("twice.json", '{"base": {"views": 6, "views": 7}}', "key 'views' appears twice"),
    ("deep.yaml", "base: " + "[" * 100000 + "]" * 100000 + "\n", "nests deeper than 64 levels"),
    ("deep.json", '{"base": ' + "[" * 100000 + "]" * 100000 + "}", "nests deeper than 64 levels"),
    ("binary.yaml", b"base: \xff\xfe\n", "not UTF-8 text"),
])
def test_a_sweep_file_is_bounded_before_anything_is_built_from_it(tmp_path, name, text, says):
    import resource
    import time
    f = tmp_path / name
    (f.write_bytes if isinstance(text, bytes) else f.write_text)(text)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    with pytest.raises(sweep.SweepError) as e:
        sweep.expand(f)
    assert says in str(e.value)
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024
    assert grown_mb < 200, f"reading {name} raised the peak memory by {grown_mb:.0f} MB"
    assert time.perf_counter() - t0 < 60


def test_a_fifo_or_a_device_is_not_read_as_a_sweep(tmp_path):
    fifo = tmp_path / "s.yaml"
    os.mkfifo(fifo)
    for path in (fifo, "/dev/zero"):
        with pytest.raises(sweep.SweepError, match="not a file"):
            sweep.expand(path)


# The first run of SMALL, as a one-run sweep: cheap to compute again.
ONE = {"base": SMALL["base"], "grid": {"camera.height": [0.6], "seed": [1]}}


def test_a_record_that_is_not_its_runs_is_computed_again(sequential, tmp_path, capfd):
    out, seq = sequential
    config = sweep.expand(ONE)[0]
    rid = sweep.run_id(config)
    good = json.loads((out / "runs" / f"{rid}.json").read_text())
    other = dict(good, config=dict(good["config"], views=7))
    cases = {"wrong shape": ["a", "list"], "forged": dict(other, metrics={"classification_accuracy": 1.0}),
             "metrics not numbers": dict(good, metrics={"classification_accuracy": "high"})}
    for what, record in cases.items():
        target = tmp_path / what.replace(" ", "_")
        (target / "runs").mkdir(parents=True)
        (target / "runs" / f"{rid}.json").write_text(json.dumps(record))
        computed = []
        rows = sweep.run_sweep(ONE, target, progress=False, on_result=computed.append)
        assert [r["id"] for r in computed] == [rid], what
        assert rows["classification_accuracy"].tolist() == [good["metrics"]["classification_accuracy"]], what
        assert "the run is computed again" in capfd.readouterr().err
    # Something other than a file in a record's place: refused before any run, nothing left behind.
    target = tmp_path / "folder"
    (target / "runs" / f"{rid}.json").mkdir(parents=True)
    with pytest.raises(sweep.SweepError, match=f"{rid}.json is not a file"):
        sweep.run_sweep(ONE, target, progress=False)
    assert sorted(p.name for p in (target / "runs").iterdir()) == [f"{rid}.json"]


def test_a_results_folder_that_cannot_be_written_is_one_line(tmp_path):
    import subprocess
    import sys
    good = tmp_path / "one.json"
    good.write_text(json.dumps(ONE))
    a_file = tmp_path / "file"
    a_file.write_text("x")
    for out, says in ((a_file, "is a file, not a folder"), (a_file / "sub", "cannot be made"),
                      (Path("/proc/grasp-sweep"), "cannot be made")):
        with pytest.raises(sweep.SweepError, match=says):
            sweep.run_sweep(ONE, out, progress=False)
        r = subprocess.run([sys.executable, "-m", "grasp.sweep", str(good), "--out", str(out), "--no-progress"],
                           capture_output=True, text=True)
        assert r.returncode == 2 and says in r.stderr and "Traceback" not in r.stderr, r.stderr
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_a_run_over_its_time_limit_is_stopped_and_the_others_finish(sequential, tmp_path):
    import time
    out, seq = sequential
    # With a generous limit a run in its own process gives the numbers of a run here.
    limited = sweep.run_sweep(ONE, tmp_path / "limited", progress=False, run_timeout=600)
    config = sweep.expand(ONE)[0]
    assert limited["classification_accuracy"].tolist() == \
        [json.loads((out / "runs" / f"{sweep.run_id(config)}.json").read_text())["metrics"]["classification_accuracy"]]
    host = json.loads((tmp_path / "limited" / "results.jsonl").read_text())["host"]
    assert int(host.split(":")[1]) != os.getpid()  # its own process ran it
    # A run of 360 views takes half a minute: at a limit of 5 s it is stopped; the small one
    # (under a second, its process's start included) finishes.
    slow = {"base": dict(SMALL["base"], views=360, demo_stride=1), "runs": [{}, {"views": 6, "demo_stride": 3}]}
    slow["base"].pop("camera")
    t0 = time.perf_counter()
    with pytest.raises(sweep.SweepError, match="1 of 2 runs failed") as e:
        sweep.run_sweep(slow, tmp_path / "slow", progress=False, run_timeout=5)
    assert "took longer than its limit of 5 s" in str(e.value)
    assert time.perf_counter() - t0 < 120
    failures = [json.loads(line) for line in (tmp_path / "slow" / "failures.jsonl").read_text().splitlines()]
    assert len(failures) == 1 and failures[0]["config"]["views"] == 360
    assert len(list((tmp_path / "slow" / "runs").glob("*.json"))) == 1
    with pytest.raises(sweep.SweepError, match="run_timeout must be a positive number"):
        sweep.run_sweep(ONE, tmp_path / "x", progress=False, run_timeout=-1)


def test_skip_unusable_views_reaches_training_and_leaves_other_runs_ids_alone():
    plain, skipping = sweep.expand({"base": {"experiments": ["real_captures"]},
                                    "runs": [{}, {"skip_unusable_views": True}]})
    assert "skip_unusable_views" not in plain  # a run without it has the id it always had
    assert sweep._train_options(plain).skip_unusable_views is False
    assert sweep._train_options(skipping).skip_unusable_views is True


def test_model_selection_does_not_fall_to_zero_under_leave_one_out():
    # Every candidate scored 100 % under the selection's stratified folds; the first of them, the
    # most regularised (degree 1, C 0.1), held every α at its bound and predicted each
    # held-out view of leave-one-out as another class: 0 %. Ties are broken by held-out hinge.
    for seed in (1, 2):
        config = sweep.expand({"base": {"objects": ["mug", "coffee_can", "drill"], "views": 12, "seed": seed,
                                        "camera": {"preset": "bumblebee2_head", "height": 0.5, "pitch": 45},
                                        "experiments": ["classification"]}})[0]
        assert sweep.run(config)["metrics"]["classification_accuracy"] >= 0.9
