"""The GIL is released during long calls; progress callbacks can cancel, fail and be
interrupted, and their exception comes back unchanged."""

import _thread
import signal
import sys
import threading

import numpy as np
import pytest

import grasp
from conftest import scene, train_options


def test_training_releases_the_gil(dataset):
    """With a huge switch interval a thread only runs when another releases the GIL, so the
    worker can only see state == "training" if train() released it."""
    state = {"now": "before", "seen": None}
    go = threading.Event()

    def worker():
        go.wait()
        total = 0
        for i in range(200_000):  # Python work: needs the GIL
            total += i
        state["seen"] = state["now"]

    old = sys.getswitchinterval()
    t = threading.Thread(target=worker)
    t.start()
    try:
        sys.setswitchinterval(1000.0)
        state["now"] = "training"
        go.set()
        grasp.Context().train(dataset, train_options())
        state["now"] = "returned"
    finally:
        sys.setswitchinterval(old)
        t.join()
    assert state["seen"] == "training"


def test_concurrent_orients_from_python_threads_agree(trained):
    scenes = [scene(name, theta=th, seed=s) for s, (name, th) in
              enumerate([("mug", 0.3), ("box", 1.2), ("ell", 2.5), ("can", 4.0)])]
    expected = [trained.orient(x, p).pose for x, p in scenes]
    results = {}

    def work(k):
        for rep in range(5):
            for i, (x, p) in enumerate(scenes):
                results[(k, rep, i)] = trained.orient(x, p).pose

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 4 * 5 * len(scenes)
    for (k, rep, i), pose in results.items():
        np.testing.assert_array_equal(pose, expected[i])


def test_progress_reports_stages_and_increasing_fractions(dataset):
    seen = []
    report = grasp.Context().train(dataset, train_options(), progress=lambda s, f: seen.append((s, f)))
    fractions = [f for _, f in seen]
    assert fractions == sorted(fractions) and 0 < fractions[-1] <= 1
    assert {s for s, _ in seen} >= {grasp.TrainStage.VIEWS, grasp.TrainStage.CLASSIFIER}
    assert report.views == dataset.view_count and report.classes == 4


def test_an_exception_in_the_callback_stops_training_and_is_re_raised_unchanged(dataset):
    ctx = grasp.Context()
    calls = []
    boom = ValueError("stop here")

    def progress(stage, fraction):
        calls.append(fraction)
        if len(calls) == 3:
            raise boom

    with pytest.raises(ValueError) as e:
        ctx.train(dataset, train_options(), progress=progress)
    assert e.value is boom
    assert len(calls) == 3          # not called again once it failed
    assert not ctx.trained          # training changed nothing


def test_return_values_are_ignored_and_raising_cancelled_error_cancels(dataset):
    ctx = grasp.Context()
    ctx.train(dataset, train_options(), progress=lambda s, f: True)  # e.g. tqdm.update() → True
    assert ctx.trained

    def stop(stage, fraction):
        if fraction > 0.5:
            raise grasp.CancelledError("enough")

    with pytest.raises(grasp.CancelledError, match="enough"):
        ctx.cross_validate(dataset, train_options(), progress=stop)
    fresh = grasp.Context()
    with pytest.raises(grasp.CancelledError):
        fresh.train(dataset, train_options(), progress=stop)
    assert not fresh.trained


def test_ctrl_c_during_training_cancels_it(dataset):
    # Python installs its KeyboardInterrupt handler only when SIGINT was not ignored at start-up
    # (a background job of a non-interactive shell inherits SIG_IGN, and interrupt_main() then
    # does nothing): install it for this test, as an interactive session has it.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    ctx = grasp.Context()
    calls = []

    def progress(stage, fraction):
        calls.append(fraction)
        if len(calls) == 2:
            _thread.interrupt_main()  # what Ctrl-C does: a pending SIGINT

    try:
        with pytest.raises(KeyboardInterrupt):
            ctx.train(dataset, train_options(), progress=progress)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert not ctx.trained
