"""The simulator (grasp._grasp.sim): objects, scenes, rendering, the teacher, the grasp check
and training-set generation. Importing it raises ImportError when the library was built
without the simulator; ``grasp.HAVE_SIM`` says whether it was.

    import grasp.sim as sim
    scene = sim.Scene()
    scene.set_object(sim.builtin("mug"), x=0.6, y=0.0, theta=0.5)
    shot = sim.render(scene, seed=3)          # shot.xyz, shot.rgb, shot.label; shot.frame
    poses = sim.teach(scene, count=50)        # (n, 4, 4) demonstrated tool poses
    sim.check_grasp(scene, poses[0]).ok       # True
"""

from . import _grasp

if not hasattr(_grasp, "sim"):
    raise ImportError("grasp was built without the simulator (no grasp_sim target): grasp.sim is unavailable")

_sim = _grasp.sim
__all__ = [n for n in dir(_sim) if not n.startswith("_")]
globals().update({n: getattr(_sim, n) for n in __all__})

#: rotational symmetry order about the vertical of the built-in objects (Object.symmetry, from
#: their shapes in src/sim/object.cpp): 1 asymmetric, 2 partially symmetric (a half turn maps
#: the body onto itself), 0 symmetric (cans and round bottles: their rotation is not observable)
SYMMETRY = {n: builtin(n).symmetry for n in builtin_names()}


def training_objects():
    """The six built-in training objects (grasp.sim.Object), in the paper's order."""
    return [builtin(n) for n in builtin_names() if builtin(n).set == ObjectSet.TRAINING]


def novel_objects():
    """The eight built-in novel objects; ``similar_to`` names the training class each
    resembles ("" for completely novel ones)."""
    return [builtin(n) for n in builtin_names() if builtin(n).set == ObjectSet.NOVEL]


__all__ += ["SYMMETRY", "training_objects", "novel_objects"]
