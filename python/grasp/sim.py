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
