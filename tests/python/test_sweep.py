"""grasp.sweep: configurations checked before any run, the same numbers whoever runs them
(sequentially, a process pool, a Dask LocalCluster of 2 worker processes), resumption, and a
worker killed mid-sweep losing no run."""

import concurrent.futures
import json
import os
import signal

import pytest

import grasp
import grasp.sweep as sweep

distributed = pytest.importorskip("distributed")
pytestmark = pytest.mark.skipif(not grasp.HAVE_SIM, reason="grasp was built without the simulator")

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
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as c, distributed.Client(c) as client:
        yield c, client


@pytest.mark.parametrize("bad, says", [
    ({"base": {"veiws": 6}}, "run 1: unknown key 'veiws'"),
    ({"base": {"objects": ["mug", "teapot"]}}, "'objects' names 'teapot'"),
    ({"grid": {"camera.hieght": [0.5]}}, "unknown key 'camera.hieght'"),
    ({"grid": {"camera.height": [0.5]}}, "'camera.height' and 'camera.pitch' go together"),
    ({"base": {"camera": {"height": 9, "pitch": 45}}}, "'camera.height' must be a number in"),
    ({"base": {"svm": {"degree": 3}}}, "unknown key 'svm.degree'"),
    ({"base": {"experiments": ["accuracy"]}}, "'experiments' names 'accuracy'"),
    ({"base": {"views": 0}}, "'views' must be an integer >= 1"),
    ({"grid": {"seed": [1, 1]}}, "run 2 repeats an earlier run"),
    ({"base": {}, "grd": {}}, "unknown key 'grd' in the sweep"),
    ({"base": {"experiments": ["real_captures"], "captures": "/nonexistent"}}, "'captures' must be a folder"),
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
