"""Sweeps: many runs of simulate → train → experiments, each from its own configuration, run
one after the other, on any ``concurrent.futures.Executor``, or on a Dask cluster
(``dask.distributed.Client``, local or remote).

A sweep is a base run configuration and a grid (every combination of the listed values) or a
list of runs, from a YAML or JSON file or a dict::

    base:  {objects: [mug, coffee_can, drill], views: 12, experiments: [classification]}
    grid:  {camera.height: [0.4, 0.7], camera.pitch: [30, 45], seed: [1, 2]}

Dotted keys set a field of a nested setting (``camera.height`` of ``camera``). The keys of a
run, and what each means, are RUN_KEYS'; a sweep naming anything else is refused before any run
starts, the message naming the key. Each run simulates its own dataset from its seed on the
machine that runs it (nothing but its configuration is sent to a worker), trains a context,
and runs its experiments; it returns a record ``{"id", "config", "metrics", "seconds", "host"}``
whose metrics depend only on the configuration (same seeds: same numbers, whoever runs it).

Results: each finished run is written at once to ``OUT/runs/<id>.json`` (atomically: a
temporary file renamed), so a sweep stopped by a crash or Ctrl-C loses no finished run, and
run again with the same OUT computes only what is missing (a record that is not its run's is
computed again). At the end ``OUT/results.jsonl``
holds every run of the sweep, in the sweep's order. :func:`run_sweep` returns them as a table
(a pandas DataFrame; a list of dicts without pandas).

A run that raises is not run again: the others finish and it is listed, with its error, in
``OUT/failures.jsonl``. With a per-run time limit (``run_timeout``, ``--run-timeout``) each run
has a process of its own, stopped at the limit: a run that hangs or crashes fails alone.

Input is bounded before anything is built from it: a sweep file of at most 1 MiB, 64 levels and
100,000 values with its YAML aliases expanded, no key twice in a mapping; at most 100,000 runs
(a grid is counted first); every integer key within INTEGER_RANGES.

Command line::

    python -m grasp.sweep SWEEP.yaml --out DIR [--scheduler tcp://HOST:8786 | --local N]
                          [--plot FILE METRIC[,METRIC] X [HUE] [--plot-logx]] [--no-progress]
                          [--run-timeout SECONDS]
    python -m grasp.sweep --dask-config      # DASK_CONFIG as a Dask YAML file, for other machines
"""

import copy
import functools
import hashlib
import itertools
import json
import math
import os
import socket
import sys
import time
from pathlib import Path
from typing import Callable, Dict, Iterable, List, Optional

import numpy as np

from . import _grasp

#: The keys of a run and their defaults.
#: objects: built-in simulator objects (grasp.sim builtin_names(); None: the six training
#: objects), or with mesh_dir, meshes of that folder (grasp.sim.mesh_folder; None: all of it).
#: mesh_dir: a folder of meshes every worker can read at the same path (e.g. the repository's
#: data/meshes/ycb); each worker process loads a mesh once, however many runs use it, and keeps
#: it (restart long-lived dask-workers after changing a mesh or a capture in place).
#: camera: a preset name (grasp.sim camera_preset), or a mapping of: preset; like, a capture
#: (an RGB-D folder or a file the camera_files driver reads) whose camera is measured
#: (grasp.sim.camera_like; the preset then defaults to realsense_d435 for an RGB-D folder, as
#: `grasp simulate --camera-like` does); height (metres above
#: the table) with pitch (degrees down): the camera placed there looking along +x at the
#: object's place (0.6, 0) on the table.
#: noise: the stereo noise model of the simulated frames: a grasp.sim noise_preset name or a
#: mapping of preset and NoiseParams fields (sigma_disparity, dropout, ...); None: the
#: camera's, active_stereo for a realsense_d435 or a camera like an RGB-D capture,
#: passive_stereo otherwise. noisy: false renders ideal frames, for training and trials.
#: views, demo_stride, demo_scale, seed: grasp.sim.generate_training_set's (seed also seeds
#: the context and the experiments).
#: svm: fields of TrainOptions.svm (degrees, cs, coef0s, folds, ...); preprocess: fields of
#: TrainOptions.preprocess (the model keeps them for orienting too); grid_size: the grid
#: feature's cells per side (the paper's 50). experiments: any of
#: "classification" (cross-validation accuracy, `folds` folds, 0: leave-one-out),
#: "real_captures" (accuracy on the labelled captures of `captures`, default the repository's)
#: and "grasp_success" (grasp.eval.grasp_success over `rotations` rotations of the trained
#: objects, judged by `judge`: "geometric", the grasp check, or "physics", MuJoCo too, whose
#: two verdicts are the metrics grasp_success_physics_closed (the paper's criterion) and
#: grasp_success_physics (held); with `fit_check`, layer 3's fit check for the simulated hand,
#: as `grasp demo` does). skip_unusable_views: train without the views whose object is not
#: found (TrainOptions.skip_unusable_views; the metric skipped_views counts them), for the
#: experiments that train (real_captures, grasp_success; classification cross-validates every
#: view). A run's configuration holds the key only when true, so the ids of runs without it
#: stay what they were.
RUN_KEYS = {
    "objects": None,
    "mesh_dir": None,
    "camera": "bumblebee2_head",
    "noise": None,
    "views": 36,
    "demo_stride": 3,
    "demo_scale": 1.0,
    "noisy": True,
    "seed": 1,
    "svm": {},
    "preprocess": {},
    "grid_size": 50,
    "experiments": ["classification"],
    "folds": 0,
    "captures": None,
    "rotations": 10,
    "judge": "geometric",
    "fit_check": True,
    "skip_unusable_views": False,
}
#: The integer keys' ranges, checked before any run (a value the library cannot take, such as
#: views: 1e30, is refused here, not at run time): 3600 views or rotations is one per 0.1 degree;
#: seed is the library's 64-bit seed; grid_size is the grid feature's (kMaxGridSize, 256).
INTEGER_RANGES = {"views": (1, 3600), "demo_stride": (1, 3600), "seed": (0, 2 ** 64 - 1), "folds": (0, 100000),
                  "rotations": (1, 3600), "grid_size": (1, 256)}
#: demo_scale multiplies the demonstrations per view (the objects' own counts at 1).
MAX_DEMO_SCALE = 100.0
#: The most runs one sweep may have: a grid's product is computed before any run is made.
MAX_RUNS = 100000
#: The most nodes a sweep file may hold once its YAML aliases are expanded (a grid of a few
#: hundred values holds about a thousand); a 1 KB alias bomb expands to billions.
MAX_FILE_NODES = 100000
#: The most levels a sweep file may nest (a sweep needs four or five).
MAX_FILE_DEPTH = 64
#: The largest sweep file read.
MAX_FILE_BYTES = 1 << 20
EXPERIMENTS = ("classification", "real_captures", "grasp_success")
CAMERA_KEYS = ("preset", "like", "height", "pitch")
#: The keys whose fields a dotted key sets (camera.height, svm.cs, noise.sigma_disparity).
NESTED_KEYS = ("camera", "noise", "svm", "preprocess")
#: Where the simulated objects stand (generate_training_set's default position).
OBJECT_PLACE = (0.6, 0.0)


class SweepError(ValueError):
    """A sweep that cannot run: a bad configuration (the message names the key), or runs that
    failed (the message names them)."""


# ---- configurations -----------------------------------------------------------------------


def _default_captures() -> str:
    from .datasets import data_dir
    return str(Path(data_dir()) / "captures" / "realsense_tabletop")


def _check_run(run: dict, where: str) -> dict:
    """The run with defaults filled in; SweepError naming the key when something is wrong."""
    from . import sim
    for key in run:
        if key not in RUN_KEYS:
            raise SweepError(f"{where}: unknown key '{key}' (known: {', '.join(RUN_KEYS)})")
    out = copy.deepcopy(RUN_KEYS)
    out.update(copy.deepcopy(run))

    def need(ok, key, what):
        if not ok:
            raise SweepError(f"{where}: '{key}' must be {what} (it is {out[key]!r})")

    def integer(key, low, high):
        need(isinstance(out[key], int) and not isinstance(out[key], bool) and low <= out[key] <= high, key,
             f"an integer in [{low}, {high}]")

    # Paths are made absolute here, where the sweep is read (relative to its working
    # directory; symbolic links kept, as other machines may mount the data elsewhere beneath
    # the same path): a worker has another working directory.
    if out["mesh_dir"] is not None:
        need(isinstance(out["mesh_dir"], str) and Path(out["mesh_dir"]).is_dir(), "mesh_dir",
             "a folder of meshes that every worker can read")
        out["mesh_dir"] = os.path.abspath(out["mesh_dir"])
        try:
            known = sim.mesh_folder_names(out["mesh_dir"])
        except Exception as e:
            raise SweepError(f"{where}: 'mesh_dir': {e}") from None
        what = f"a mesh of {out['mesh_dir']}"
    else:
        known = sim.builtin_names()
        what = "a built-in object"
    if out["objects"] is None and out["mesh_dir"] is not None:
        out["objects"] = list(known)  # what this machine's folder holds, so the run's id says it
    if out["objects"] is not None:
        need(isinstance(out["objects"], list) and out["objects"] and all(isinstance(o, str) for o in out["objects"]),
             "objects", "a non-empty list of names")
        for o in out["objects"]:
            if o not in known:
                raise SweepError(f"{where}: 'objects' names '{o}', not {what} (known: {', '.join(known)})")
        if len(set(out["objects"])) != len(out["objects"]):
            raise SweepError(f"{where}: 'objects' names an object twice")
    cam = out["camera"]
    if isinstance(cam, str):
        cam = {"preset": cam}
    need(isinstance(cam, dict), "camera", "a preset name or a mapping of preset, like, height, pitch")
    for k in cam:
        if k not in CAMERA_KEYS:
            raise SweepError(f"{where}: unknown key 'camera.{k}' (known: {', '.join('camera.' + c for c in CAMERA_KEYS)})")
    if "like" in cam:
        if not (isinstance(cam["like"], str) and Path(cam["like"]).exists()):
            raise SweepError(f"{where}: 'camera.like' must be a capture that every worker can read (it is {cam['like']!r})")
        cam["like"] = os.path.abspath(cam["like"])
        try:
            _capture(cam["like"])
        except Exception as e:
            raise SweepError(f"{where}: 'camera.like': {e}") from None
    rgbd = "like" in cam and Path(cam["like"]).is_dir()  # an RGB-D capture folder (as grasp simulate)
    cam.setdefault("preset", "realsense_d435" if rgbd else RUN_KEYS["camera"])
    try:
        sim.camera_preset(cam["preset"])
    except Exception as e:
        raise SweepError(f"{where}: 'camera.preset': {e}") from None
    if ("height" in cam) != ("pitch" in cam):
        raise SweepError(f"{where}: 'camera.height' and 'camera.pitch' go together")
    if "height" in cam:
        for k, low, high in (("height", 0.05, 5.0), ("pitch", 5.0, 90.0)):
            v = cam[k]
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and low <= v <= high):
                raise SweepError(f"{where}: 'camera.{k}' must be a number in [{low}, {high}] (it is {v!r})")
    out["camera"] = cam
    noise = {} if out["noise"] is None else out["noise"]
    if isinstance(noise, str):
        noise = {"preset": noise}
    need(isinstance(noise, dict), "noise", "a noise preset name or a mapping of preset and NoiseParams fields")
    active = cam["preset"] == "realsense_d435" or rgbd
    noise.setdefault("preset", "active_stereo" if active else "passive_stereo")  # the camera's
    _noise(noise, where)
    out["noise"] = noise
    for key, (low, high) in INTEGER_RANGES.items():
        integer(key, low, high)
    need(isinstance(out["demo_scale"], (int, float)) and not isinstance(out["demo_scale"], bool)
         and 0 < out["demo_scale"] <= MAX_DEMO_SCALE, "demo_scale", f"a number in (0, {MAX_DEMO_SCALE}]")
    need(isinstance(out["noisy"], bool), "noisy", "true or false")
    need(isinstance(out["skip_unusable_views"], bool), "skip_unusable_views", "true or false")
    _train_options(out, where)
    need(isinstance(out["experiments"], list) and out["experiments"], "experiments", "a non-empty list")
    for e in out["experiments"]:
        if e not in EXPERIMENTS:
            raise SweepError(f"{where}: 'experiments' names '{e}' (known: {', '.join(EXPERIMENTS)})")
    if out["skip_unusable_views"] and "classification" in out["experiments"]:
        raise SweepError(f"{where}: 'skip_unusable_views' is for the experiments that train (real_captures, "
                         "grasp_success); 'classification' cross-validates every view")
    if not out["skip_unusable_views"]:
        del out["skip_unusable_views"]  # absent when false: the ids of earlier sweeps' runs hold
    need(out["judge"] in ("geometric", "physics"), "judge", '"geometric" or "physics"')
    need(isinstance(out["fit_check"], bool), "fit_check", "true or false")
    if out["judge"] == "physics" and not getattr(sim, "HAVE_PHYSICS", False):
        raise SweepError(f"{where}: 'judge' is \"physics\" but grasp was built without MuJoCo")
    if "real_captures" in out["experiments"]:
        if out["captures"] is None:
            out["captures"] = _default_captures()
        need(isinstance(out["captures"], str) and Path(out["captures"]).is_dir(), "captures",
             "a folder of labelled captures that every worker can read")
        out["captures"] = os.path.abspath(out["captures"])
    return out


def _set_fields(target, fields: dict, head: str, where: str, skip=()):
    """Sets the fields of an options object (NoiseParams, TrainOptions.svm, ...) from a run's
    mapping `head`; SweepError naming 'head.field' for a field it lacks or a value it refuses."""
    for k, v in fields.items():
        if k in skip:
            continue
        if not isinstance(k, str) or k.startswith("_") or not hasattr(target, k) or callable(getattr(target, k)):
            raise SweepError(f"{where}: unknown key '{head}.{k}'")
        try:
            setattr(target, k, v)
        except Exception as e:
            raise SweepError(f"{where}: '{head}.{k}': {e}") from None


def _train_options(config: dict, where: str = "run"):
    """The TrainOptions of a run: grid_size and its svm and preprocess fields set, each checked
    by the options themselves (SweepError naming the key)."""
    options = _grasp.TrainOptions()
    options.grid_size = config["grid_size"]
    options.skip_unusable_views = config.get("skip_unusable_views", False)
    for head in ("svm", "preprocess"):
        if not isinstance(config[head], dict):
            raise SweepError(f"{where}: '{head}' must be a mapping of TrainOptions.{head} fields (it is {config[head]!r})")
        _set_fields(getattr(options, head), config[head], head, where)
    try:
        options.validate()
    except Exception as e:
        raise SweepError(f"{where}: the training options: {e}") from None
    return options


def _set_dotted(run: dict, key: str, value, where: str):
    if not isinstance(key, str):
        raise SweepError(f"{where}: the key {key!r} is not a name (keys are run keys, as text)")
    head, _, field = key.partition(".")
    if not field:
        run[key] = value
        return
    if head not in NESTED_KEYS:
        raise SweepError(f"{where}: '{key}': only {', '.join(k + '.*' for k in NESTED_KEYS)} keys have fields")
    if head in ("camera", "noise") and isinstance(run.get(head), str):
        run[head] = {"preset": run[head]}
    if run.get(head) is None:
        run.pop(head, None)
    run.setdefault(head, {})
    if not isinstance(run[head], dict):
        raise SweepError(f"{where}: '{key}' needs '{head}' to be a mapping")
    run[head][field] = value


def _refuse_duplicates(pairs, where):
    out = {}
    for k, v in pairs:
        if k in out:
            raise SweepError(f"{where}: key '{k}' appears twice in one mapping")
        out[k] = v
    return out


def _check_yaml_nodes(root, where):
    """Measures the YAML document as it is with its aliases expanded — how many nodes, how
    deep — without expanding it (an alias names a node, not a copy: each node is measured once)
    and refuses duplicate keys, more than MAX_FILE_NODES nodes and a nesting deeper than
    MAX_FILE_DEPTH (an alias counted as deep as what it names)."""
    import yaml
    measured = {}  # id(node) -> (nodes, height)

    def measure(node, depth):
        if depth > MAX_FILE_DEPTH:  # also ends an alias of a node inside itself
            raise SweepError(f"{where}: nests deeper than {MAX_FILE_DEPTH} levels")
        if id(node) in measured:
            return measured[id(node)]
        children = []
        if isinstance(node, yaml.SequenceNode):
            children = node.value
        elif isinstance(node, yaml.MappingNode):
            keys = set()
            for k, v in node.value:
                if isinstance(k, yaml.ScalarNode):
                    if k.value in keys:
                        raise SweepError(f"{where}: key '{k.value}' appears twice in one mapping")
                    keys.add(k.value)
                children += [k, v]
        n, height = 1, 1
        for child in children:
            cn, ch = measure(child, depth + 1)
            n, height = n + cn, max(height, ch + 1)
        if n > MAX_FILE_NODES:
            raise SweepError(f"{where}: holds more than {MAX_FILE_NODES} values once its aliases are expanded")
        if height > MAX_FILE_DEPTH:
            raise SweepError(f"{where}: nests deeper than {MAX_FILE_DEPTH} levels")
        measured[id(node)] = (n, height)
        return n, height

    if root is not None:
        measure(root, 0)


def load(path) -> dict:
    """A sweep file: YAML (.yaml, .yml) or JSON, a regular file of at most MAX_FILE_BYTES. A
    key twice in one mapping, YAML aliases that expand past MAX_FILE_NODES values and nesting
    past MAX_FILE_DEPTH are refused (SweepError), before anything is built from the file."""
    path = Path(path)
    try:
        if not path.is_file():
            raise SweepError(f"{path}: not a file" + ("" if path.exists() else " (it does not exist)"))
        if path.stat().st_size > MAX_FILE_BYTES:
            raise SweepError(f"{path}: larger than {MAX_FILE_BYTES >> 20} MiB; a sweep file is a few kB")
        with open(path, "rb") as f:
            raw = f.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise SweepError(f"{path}: cannot be read: {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SweepError(f"{path}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    try:
        if path.suffix in (".yaml", ".yml"):
            import yaml
            try:
                loader = yaml.SafeLoader(text)  # composed once: measured, then built
                try:
                    root = loader.get_single_node()
                    _check_yaml_nodes(root, str(path))
                    spec = loader.construct_document(root) if root is not None else None
                finally:
                    loader.dispose()
            except yaml.YAMLError as e:
                raise SweepError(f"{path}: not YAML: {e}") from None
            except SweepError:
                raise
            except (ValueError, TypeError) as e:  # a tag its value does not fit: !!float runs
                raise SweepError(f"{path}: not YAML: a tagged value: {e}") from None
        else:
            spec = json.loads(text, object_pairs_hook=lambda pairs: _refuse_duplicates(pairs, str(path)))
    except json.JSONDecodeError as e:
        raise SweepError(f"{path}: not JSON: {e}") from None
    except RecursionError:
        raise SweepError(f"{path}: nests deeper than {MAX_FILE_DEPTH} levels") from None
    if not isinstance(spec, dict):
        raise SweepError(f"{path}: a sweep is a mapping with 'base' and 'grid' or 'runs'")
    return spec


class Runs(list):
    """The checked runs of a sweep, as :func:`expand` returns them (run_sweep takes them as they
    are, without checking them again)."""


def expand(sweep) -> List[dict]:
    """The sweep's runs (:class:`Runs`), each complete and checked (SweepError naming the key
    otherwise), in the sweep's order: the grid's combinations with its last key varying
    fastest, or the list's runs, each over `base`. A path is read with :func:`load`. A grid is
    counted before any of its runs is made: more than MAX_RUNS is refused."""
    if isinstance(sweep, Runs):
        return sweep
    if not isinstance(sweep, dict):
        sweep = load(sweep)
    for k in sweep:
        if k not in ("base", "grid", "runs"):
            raise SweepError(f"unknown key '{k}' in the sweep (known: base, grid, runs)")
    if "grid" in sweep and "runs" in sweep:
        raise SweepError("a sweep has a 'grid' or a list of 'runs', not both")
    given = sweep.get("base") or {}
    if not isinstance(given, dict):
        raise SweepError("'base' must be a mapping of run keys")
    base: dict = {}
    for k, v in given.items():
        _set_dotted(base, k, copy.deepcopy(v), "base")
    changes: List[dict] = [{}]
    if "grid" in sweep:
        grid = sweep["grid"]
        if not isinstance(grid, dict) or not grid:
            raise SweepError("'grid' must map keys to lists of values")
        for k, values in grid.items():
            if not isinstance(values, list) or not values:
                raise SweepError(f"grid: '{k}' must be a non-empty list of values")
        count = math.prod(len(v) for v in grid.values())
        if count > MAX_RUNS:
            raise SweepError(f"the grid makes {count:,} runs (the product of its lists' lengths); a sweep has at most "
                             f"{MAX_RUNS:,}")
        changes = (dict(zip(grid, combo)) for combo in itertools.product(*grid.values()))
    elif "runs" in sweep:
        if not isinstance(sweep["runs"], list) or not all(isinstance(r, dict) for r in sweep["runs"]):
            raise SweepError("'runs' must be a list of mappings")
        if len(sweep["runs"]) > MAX_RUNS:
            raise SweepError(f"the sweep lists {len(sweep['runs']):,} runs; a sweep has at most {MAX_RUNS:,}")
        changes = sweep["runs"]
    runs, seen = Runs(), set()
    for i, change in enumerate(changes):
        where = f"run {i + 1}"
        run = copy.deepcopy(base)
        for k, v in change.items():
            _set_dotted(run, k, v, where)
        run = _check_run(run, where)
        rid = run_id(run)
        if rid in seen:
            raise SweepError(f"{where} repeats an earlier run of the sweep")
        seen.add(rid)
        runs.append(run)
    return runs


def run_id(run: dict) -> str:
    """A run's name: the first 16 hex digits of the SHA-256 of its canonical JSON."""
    return hashlib.sha256(json.dumps(run, sort_keys=True).encode()).hexdigest()[:16]


# ---- one run --------------------------------------------------------------------------------


@functools.lru_cache(maxsize=None)
def _capture(path: str):
    """The frame of capture `path` (read once per process)."""
    with _grasp.Camera.open("camera_files", {"path": path}) as cam:
        return cam.capture()


@functools.lru_cache(maxsize=None)
def _mesh(mesh_dir: str, name: str):
    """Mesh `name` of `mesh_dir` (loaded once per process: a worker keeps the meshes its runs use)."""
    from . import sim
    return sim.mesh_folder(mesh_dir, [name])[0]


def _objects(config: dict):
    from . import sim
    if config["mesh_dir"] is not None:  # expand() has listed the folder's meshes in objects
        return [_mesh(config["mesh_dir"], n) for n in config["objects"]]
    return [sim.builtin(n) for n in config["objects"]] if config["objects"] else sim.training_objects()


def _noise(spec: dict, where: str = "run"):
    """NoiseParams of a noise mapping (its preset, then its fields); SweepError naming the key."""
    from . import sim
    try:
        noise = sim.noise_preset(spec["preset"])
    except Exception as e:
        raise SweepError(f"{where}: 'noise': {e}") from None
    _set_fields(noise, spec, "noise", where, skip=("preset",))
    try:
        noise.validate()
    except Exception as e:
        raise SweepError(f"{where}: 'noise': {e}") from None
    return noise


def _camera(spec: dict):
    from . import sim
    cam = sim.camera_preset(spec["preset"])
    if "like" in spec:
        preset = cam
        cam = sim.camera_like(_capture(spec["like"]), position=np.array(OBJECT_PLACE), base=preset)
        if "height" in spec:  # placed elsewhere: the preset's depth range, not the capture's
            cam.min_depth, cam.max_depth = preset.min_depth, preset.max_depth
    if "height" in spec:
        h, pitch = float(spec["height"]), math.radians(float(spec["pitch"]))
        target = np.array([OBJECT_PLACE[0], OBJECT_PLACE[1], 0.0])
        eye = target + np.array([-h / math.tan(pitch), 0.0, h])
        cam.pose = sim.look_at(eye, target)
    return cam


def simulate(config: dict):
    """A run's world and training set (a configuration from :func:`expand`), on the calling
    thread: (dataset, objects, camera, noise, summary), the noise disabled for ideal frames
    (noisy false). The same configuration gives the same dataset anywhere."""
    from . import sim
    objects = _objects(config)
    dataset = _grasp.Dataset()
    camera = _camera(config["camera"])
    noise = _noise(config["noise"])
    if not config["noisy"]:
        noise.enabled = False
    made = sim.generate_training_set(dataset, objects, views=config["views"], demo_stride=config["demo_stride"],
                                     demo_scale=float(config["demo_scale"]), noisy=config["noisy"],
                                     seed=config["seed"], camera=camera, position=np.array(OBJECT_PLACE), threads=1,
                                     noise=noise)
    return dataset, objects, camera, noise, made


def run(config: dict) -> dict:
    """One run (a configuration from :func:`expand`): simulates its dataset (:func:`simulate`),
    trains, runs its experiments. Returns {"id", "config", "metrics", "seconds", "host"}.
    Everything random is seeded by the configuration, and the work runs on the calling thread."""
    from . import eval as ev
    from . import sim
    t0 = time.perf_counter()
    seed = config["seed"]
    dataset, objects, camera, noise, made = simulate(config)
    options = _train_options(config)
    demonstrated = len(objects) * len(range(0, config["views"], config["demo_stride"]))
    metrics: Dict[str, float] = {"views": made.views, "demonstrations": made.demonstrations,
                                 "demonstrations_per_view": made.demonstrations / demonstrated}
    experiments = config["experiments"]
    if "classification" in experiments:
        cv = ev.cross_validation(dataset, options, _grasp.Context(seed=seed), folds=config["folds"], progress=False)
        metrics["classification_accuracy"] = float(cv.accuracy)
    if "real_captures" in experiments or "grasp_success" in experiments:
        context = _grasp.Context(seed=seed)
        report = context.train(dataset, options)
        metrics["skipped_views"] = len(report.skipped_views)
        if "real_captures" in experiments:
            r = ev.real_captures(context, config["captures"])
            metrics.update(real_captures_accuracy=float(r.accuracy), real_captures_correct=int(r.correct),
                           real_captures_judged=int(r.judged))
        if "grasp_success" in experiments:
            scene = sim.Scene()
            scene.camera = camera  # the frames of the robot's camera and noise, as trained for
            g = ev.grasp_success(context, objects, rotations=config["rotations"], seed=seed, progress=False,
                                 judge=config["judge"], scene=scene, noise=noise, fit_check=config["fit_check"])
            trials = len(g.trials)
            metrics["grasp_success"] = sum(t["ok"] for t in g.trials) / trials if trials else float("nan")
            for group, rate in g.rates.items():
                metrics["grasp_success_" + group.replace(" ", "_")] = float(rate)
            if g.physics_rates is not None:  # held, and closed (the paper's verdict)
                for key, metric in (("physics_ok", "grasp_success_physics"),
                                    ("physics_closed", "grasp_success_physics_closed")):
                    metrics[metric] = sum(t[key] for t in g.trials) / trials if trials else float("nan")
    return {"id": run_id(config), "config": config, "metrics": metrics,
            "seconds": time.perf_counter() - t0, "host": f"{socket.gethostname()}:{os.getpid()}"}


# ---- running a sweep ------------------------------------------------------------------------


def _write_atomically(path: Path, text: str):
    """Writes `text` to a temporary file beside `path` and renames it there; SweepError naming
    `path` when it cannot be written, and no temporary left behind."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        try:
            tmp.unlink()
        except OSError:
            pass
        raise SweepError(f"{path} cannot be written: {e.strerror or e}") from None


#: The keys of a run's record (OUT/runs/<id>.json).
RECORD_KEYS = ("id", "config", "metrics", "seconds", "host")
#: The largest run record read when a sweep resumes.
MAX_RECORD_BYTES = 16 << 20


def _number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _record_problem(record, config: dict) -> str:
    """Why `record` is not the record of run `config` ('' when it is)."""
    if not isinstance(record, dict) or sorted(record) != sorted(RECORD_KEYS):
        return f"it is not a run record (a mapping of {', '.join(RECORD_KEYS)})"
    if record["config"] != json.loads(json.dumps(config)) or record["id"] != run_id(config):
        return "it is the record of another configuration"
    metrics = record["metrics"]
    if not isinstance(metrics, dict) or not all(isinstance(k, str) and _number(v) for k, v in metrics.items()):
        return "its metrics are not a mapping of names to numbers"
    if not (_number(record["seconds"]) and record["seconds"] >= 0) or not isinstance(record["host"], str):
        return "its seconds or host are not a duration and a name"
    return ""


def _resumed(path: Path, config: dict):
    """The record at `path` when it is run `config`'s, else None (the run is computed again, and
    stderr says why); SweepError when something other than a file is in its place."""
    if not os.path.lexists(path):
        return None
    if not path.is_file():
        raise SweepError(f"{path} is not a file; the record of run {run_id(config)} goes there: remove it")
    try:
        if path.stat().st_size > MAX_RECORD_BYTES:
            raise ValueError(f"larger than {MAX_RECORD_BYTES >> 20} MiB")
        record = json.loads(path.read_text())
        problem = _record_problem(record, config)
    except (OSError, ValueError) as e:  # JSONDecodeError and UnicodeDecodeError are ValueErrors
        problem = f"it cannot be read ({e})"
    if problem:
        print(f"grasp.sweep: {path}: {problem}: the run is computed again", file=sys.stderr)
        return None
    return record


def _results_folder(out: Path):
    """Makes OUT/runs and checks that it can be written; SweepError naming OUT otherwise."""
    if out.exists() and not out.is_dir():
        raise SweepError(f"the results folder {out} is a file, not a folder")
    try:
        (out / "runs").mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise SweepError(f"the results folder {out} cannot be made: {e.strerror or e}") from None
    probe = out / "runs" / f".probe.{os.getpid()}"
    _write_atomically(probe, "")
    probe.unlink()


class RunFailed(RuntimeError):
    """A run in its own process (run_timeout) that raised, took longer than its limit, or whose
    process died; the message says which."""


def run_limited(config: dict, timeout: Optional[float] = None) -> dict:
    """:func:`run`, here (timeout None), or in a process of its own that is stopped after
    `timeout` seconds: a run that hangs, or crashes its process, fails alone (RunFailed) and the
    sweep goes on. The process is this interpreter running ``python -m grasp.sweep --run-one``:
    it loads its own meshes and captures (a worker's cache does not reach it)."""
    if timeout is None:
        return run(config)
    import signal
    import subprocess
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.Popen([sys.executable, "-m", "grasp.sweep", "--run-one"], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, env=env, start_new_session=True)
    try:
        out, _ = p.communicate(json.dumps(config).encode(), timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        raise RunFailed(f"the run took longer than its limit of {timeout:g} s (run_timeout): stopped") from None
    except BaseException:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        raise
    if p.returncode != 0:
        how = f"signal {-p.returncode}" if p.returncode < 0 else f"status {p.returncode}"
        raise RunFailed(f"the run's process ended with {how}")
    result = json.loads(out)
    if list(result) == ["error"]:
        raise RunFailed(result["error"])
    return result


def _run_one() -> int:
    """``--run-one``: a run's configuration (JSON) on stdin, its record (or {"error"}) on stdout;
    what the run itself prints goes to stderr."""
    record_out = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    config = json.loads(sys.stdin.read())
    try:
        record = run(config)
    except Exception as e:  # noqa: BLE001  (the parent reports it as the run's failure)
        record = {"error": f"{type(e).__name__}: {e}"}
    record_out.write(json.dumps(record, allow_nan=True))
    record_out.close()
    return 0


def _flatten(record: dict) -> dict:
    row = {"id": record["id"]}
    for k, v in record["config"].items():
        if isinstance(v, dict):
            for f, x in v.items():
                row[f"{k}.{f}"] = x
        else:
            row[k] = v if not isinstance(v, list) else ",".join(map(str, v))
    row.update(record["metrics"])
    row["seconds"] = record["seconds"]
    return row


def table(records: Iterable[dict]):
    """Records as one row each (config keys dotted, metrics, seconds): a pandas DataFrame, or a
    list of dicts without pandas."""
    rows = [_flatten(r) for r in records]
    try:
        import pandas
    except ImportError:
        return rows
    return pandas.DataFrame(rows)


#: Dask settings for sweeps. A run is one CPU-bound task of seconds to minutes on a worker of
#: one thread per core, so:
#: - malloc: Dask starts its workers with MALLOC_TRIM_THRESHOLD_=65536, which fixes glibc's
#:   mmap threshold at 128 KiB, so every frame-sized buffer a run allocates is a fresh mmap,
#:   page-faulted in and unmapped again. Measured on this project's 2-core machine, one run of
#:   3 objects × 36 views, twice each: 0.35–0.45 s system time with glibc's defaults, 0.83–1.00
#:   s with Dask's setting, 0.38–0.44 s with these two (a 128 MiB trim and a 32 MiB mmap
#:   threshold: big buffers are reused, memory still returned beyond 128 MiB free).
#: - Dask's own periodic work is slowed: the worker's statistical profiler (a stack sample
#:   every 10 ms, off), the event-loop tick (20 ms), the system monitor (500 ms) and the memory
#:   monitor (100 ms; it still pauses or restarts a worker within a second). An idle
#:   LocalCluster of 2 workers used 15 % of one core with Dask's defaults, 3 % with these.
#: local_cluster() uses them; for dask-scheduler and dask-worker on other machines,
#: ``python -m grasp.sweep --dask-config`` prints them as a Dask YAML configuration file.
#: bench/sweep_bench.py measures the speed-up with and without them.
DASK_CONFIG = {
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": 128 << 20,
    "distributed.nanny.pre-spawn-environ.MALLOC_MMAP_THRESHOLD_": 32 << 20,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "200ms",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}


def _nested_dask_config() -> dict:
    nested: dict = {}
    for dotted, value in DASK_CONFIG.items():
        node = nested
        *path, last = dotted.split(".")
        for part in path:
            node = node.setdefault(part, {})
        node[last] = value
    return nested


def dask_config_yaml() -> str:
    """DASK_CONFIG as a Dask configuration file (e.g. ~/.config/dask/grasp.yaml)."""
    import yaml
    return yaml.safe_dump(_nested_dask_config(), sort_keys=True)


def local_cluster(n_workers: int):
    """A Dask LocalCluster for sweeps: `n_workers` worker processes of one thread each, with
    DASK_CONFIG, every server of it (scheduler, nannies, workers and their HTTP endpoints) on
    127.0.0.1 at a free port. Use it as a context manager, with ``distributed.Client(cluster)``."""
    import dask
    import distributed
    with dask.config.set(DASK_CONFIG):  # the scheduler's, in this process
        # The nannies' own (deep) copy of the whole configuration: a worker they start again
        # after a crash gets it too, not the defaults this process returns to.
        # dashboard_address=None would still serve HTTP on every interface at :8787 (Dask
        # 2022.12), the workers' on every interface too: both are pinned to loopback.
        return distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                        dashboard_address="127.0.0.1:0", worker_dashboard_address="127.0.0.1:0",
                                        config=copy.deepcopy(dask.config.config))


def _is_dask_client(executor) -> bool:
    return type(executor).__module__.startswith("distributed") and hasattr(executor, "scheduler_info")


def run_sweep(sweep, out, executor=None, progress: bool = True,
              on_result: Optional[Callable[[dict], None]] = None, run_timeout: Optional[float] = None):
    """Runs every run of `sweep` (a dict, a file, or :func:`expand`'s runs) not already in `out`.

    executor: None (one after the other, here), a concurrent.futures.Executor (e.g. a
    ProcessPoolExecutor), or a dask.distributed.Client: each run is one task, and a task whose
    worker dies is run again on another by the scheduler (up to its
    ``distributed.scheduler.allowed-failures``, 3 by default); a run that raises is not run
    again. on_result(record) is called for each run as it is written. Returns the table of all
    the sweep's runs (:func:`table`). When runs raised, every one that finished is written,
    the ones that raised are listed in ``OUT/failures.jsonl`` ({"id", "config", "error", "task":
    the Dask key, for client.story}; they
    are computed again when the sweep is run again), and SweepError names them.

    A record already in OUT/runs is used only when it is that run's (its configuration, id and
    the shape of a record); any other is computed again, and stderr says why. run_timeout
    (seconds, None: no limit): each run in a process of its own (:func:`run_limited`), stopped
    and failed after that long. SweepError before any run when OUT cannot be written."""
    if run_timeout is not None and not (_number(run_timeout) and 0 < run_timeout < math.inf):
        raise SweepError(f"run_timeout must be a positive number of seconds (it is {run_timeout!r})")
    runs = expand(sweep)
    out = Path(out)
    _results_folder(out)
    done: Dict[str, dict] = {}
    for config in runs:
        record = _resumed(out / "runs" / f"{run_id(config)}.json", config)
        if record is not None:
            done[run_id(config)] = record
    pending = [c for c in runs if run_id(c) not in done]
    failures: List[str] = []
    bar = None
    if progress:
        from tqdm.auto import tqdm
        bar = tqdm(total=len(runs), initial=len(runs) - len(pending), desc="runs", unit="run")

    def finished(record):
        _write_atomically(out / "runs" / f"{record['id']}.json", json.dumps(record, allow_nan=True))
        done[record["id"]] = record
        if bar:
            bar.update(1)
        if on_result:
            on_result(record)

    failed_records: List[dict] = []

    def failed(config, error, task=None):
        failures.append(f"{run_id(config)} ({error})")
        failed_records.append({"id": run_id(config), "config": config, "error": f"{type(error).__name__}: {error}",
                               "task": task})
        if bar:
            bar.update(1)

    try:
        if executor is None:
            for config in pending:
                try:
                    record = run_limited(config, run_timeout)
                except Exception as e:  # noqa: BLE001  (a run's failure is reported with the others)
                    failed(config, e)
                else:
                    finished(record)
        else:
            if _is_dask_client(executor):
                import distributed
                # One key per run and call: the same run submitted again to a client that still
                # holds its erred future (a notebook's traceback does) is computed again.
                token = os.urandom(4).hex()
                futures = {executor.submit(run_limited, c, run_timeout, key=f"grasp-run-{run_id(c)}-{token}",
                                           pure=False): c for c in pending}
                completed = distributed.as_completed(futures)
            else:
                import concurrent.futures as cf
                futures = {executor.submit(run_limited, c, run_timeout): c for c in pending}
                completed = cf.as_completed(futures)
            for future in completed:
                try:
                    record = future.result()
                except Exception as e:  # noqa: BLE001
                    failed(futures[future], e, getattr(future, "key", None))
                else:
                    finished(record)
    finally:
        if bar:
            bar.close()
        ordered = [done[run_id(c)] for c in runs if run_id(c) in done]
        _write_atomically(out / "results.jsonl", "".join(json.dumps(r, allow_nan=True) + "\n" for r in ordered))
        _write_atomically(out / "failures.jsonl", "".join(json.dumps(r) + "\n" for r in failed_records))
    if failures:
        raise SweepError(f"{len(failures)} of {len(runs)} runs failed: " + "; ".join(failures))
    return table(ordered)


# ---- command line ---------------------------------------------------------------------------


def main(argv=None) -> int:
    import argparse
    p = argparse.ArgumentParser(prog="python -m grasp.sweep", description=__doc__.split("\n\n")[0],
                                epilog="python -m grasp.sweep --dask-config prints the Dask settings for sweeps "
                                       "(DASK_CONFIG) as a YAML file, for ~/.config/dask/ on the machines of "
                                       "dask-scheduler and dask-worker.")
    if argv is None:
        argv = sys.argv[1:]
    if list(argv) == ["--dask-config"]:
        sys.stdout.write(dask_config_yaml())
        return 0
    if list(argv) == ["--run-one"]:  # run_limited's child process
        return _run_one()
    p.add_argument("sweep", help="the sweep: a YAML or JSON file")
    p.add_argument("--out", required=True, help="results folder (runs/*.json, results.jsonl); reused to resume")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="a Dask scheduler's address, e.g. tcp://host:8786")
    where.add_argument("--local", type=int, metavar="N", help="a local Dask cluster of N worker processes")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--run-timeout", type=float, metavar="SECONDS",
                   help="each run in a process of its own, stopped and failed after SECONDS (default: no limit)")
    p.add_argument("--plot", nargs="+", metavar=("FILE", "METRIC"),
                   help="at the end, draw FILE (PNG, SVG, PDF) with grasp.plot.sweep: FILE METRIC X [HUE], "
                        "e.g. camera.png real_captures_accuracy camera.height camera.pitch (METRIC: one "
                        "column or several, comma-separated)")
    p.add_argument("--plot-logx", action="store_true", help="--plot with a logarithmic x axis")
    a = p.parse_args(argv)
    if a.plot is not None and len(a.plot) not in (3, 4):
        p.error("--plot takes FILE METRIC X [HUE]")
    if a.run_timeout is not None and not 0 < a.run_timeout < math.inf:
        p.error("--run-timeout takes a positive number of seconds")
    try:
        runs = expand(a.sweep)  # a bad sweep is refused before any cluster starts
    except (SweepError, OSError, ValueError) as e:
        print(f"grasp.sweep: {e}", file=sys.stderr)
        return 2
    if a.plot:  # X and HUE are configuration columns: known now (a metric only after the runs)
        columns = {k for r in runs for k in _flatten({"id": "", "config": r, "metrics": {}, "seconds": 0.0})}
        for key in a.plot[2:]:
            if key not in columns:
                print(f"grasp.sweep: --plot: no configuration column '{key}' (columns: {', '.join(sorted(columns))})",
                      file=sys.stderr)
                return 2
    try:
        _results_folder(Path(a.out))  # and a results folder that cannot be written
    except SweepError as e:
        print(f"grasp.sweep: {e}", file=sys.stderr)
        return 2
    client = cluster = None
    t0 = time.perf_counter()
    try:
        if a.scheduler or a.local:
            import distributed
            if a.local:
                cluster = local_cluster(a.local)
                client = distributed.Client(cluster)
            else:
                client = distributed.Client(a.scheduler)
        run_sweep(runs, a.out, client, progress=not a.no_progress, run_timeout=a.run_timeout)
        status = 0
    except SweepError as e:  # the finished runs are written: summarised and drawn below
        print(f"grasp.sweep: {e}", file=sys.stderr)
        status = 1
    finally:
        if client:
            client.close()
        if cluster:
            cluster.close()
    results = Path(a.out) / "results.jsonl"
    if not results.is_file():  # the sweep stopped before its results could be written
        return status or 1
    records = [json.loads(line) for line in results.read_text().splitlines()]
    print(f"{len(records)} runs in {time.perf_counter() - t0:.1f} s; results in {results}")
    for m in sorted({k for r in records for k in r["metrics"]}):
        values = [r["metrics"][m] for r in records if not math.isnan(r["metrics"].get(m, math.nan))]
        if values:
            print(f"  {m}: mean {np.mean(values):.4g}, min {min(values):.4g}, max {max(values):.4g}")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        from . import plot
        try:
            fig = plot.sweep(table(records), *a.plot[1:], logx=a.plot_logx)
        except KeyError as e:
            print(f"grasp.sweep: --plot: {e.args[0]}", file=sys.stderr)
            return status or 2
        fig.savefig(a.plot[0], dpi=110, bbox_inches="tight")
        print(f"plot in {a.plot[0]}")
    return status


if __name__ == "__main__":
    # Run from the importable module, not this __main__ copy: a task's function is pickled by
    # reference to grasp.sweep, which a dask-worker process can import (it cannot this script).
    from grasp.sweep import main as _main
    sys.exit(_main())
