"""Simulation in pybullet: benchmark scenes, rendering, and plan execution.

A *scene folder* is the contract between the scene generator, the
perception stage, the pipeline (``owl2pddl run --scene DIR``) and the
evaluation harness (a suite is a folder of scene folders)::

    DIR/scene.json        {"format": 1, "domain": KB id, "variant": "plain"|"LO"|"MO"|"R",
                           "seed": N, "objects": [{"name", "class", "colour", "shape",
                           "size": [x, y, z], "position": [x, y, z],
                           "orientation": [x, y, z, w]}, ...], "fixtures": [...]}
    DIR/rgb.png           640x480 RGB from the fixed scene camera
    DIR/depth.npy         480x640 float32, metres
    DIR/segmentation.npy  480x640 int32, pybullet body ids (-1: background)
    DIR/camera.json       owl2pddl.perceive.CameraModel.to_dict()
    DIR/instruction.txt   one line, the spoken instruction
    DIR/problem.pddl      the ground-truth problem, derived from the simulated
                          state through the KB's domain (canonical writer)

scene.json also holds (format 1 extensions, written by ``owl2pddl scene``):
``"name"`` (the problem's name, ``<domain>-<variant>-<seed>``); ``"body"`` on
each object and fixture: its pybullet id, the value segmentation.npy holds
for it; ``"bounds": [xmin, xmax, ymin, ymax]`` on table areas (fixtures of
shape ``"region"``, which have no body); ``"table"``: {"size", "position",
"body"}; ``"goal"``: {"kind", "slots"} (see ``owl2pddl.sim.instructions``
for the kinds and what each means); ``"instruction"`` (as in
instruction.txt).  Shapes are those of ``owl2pddl.sim.spec.SHAPES``; sizes
are full extents in the body's own frame, positions the body's centre, in
metres.  The world frame: the table top is z = 0, the camera stands at +x
looking towards -x, and +y is the image's right ("left" and "right" in
names and instructions are as seen in the image).

Modules: ``spec`` (scene descriptions), ``catalogue`` (what each class
looks like), ``world`` (the pybullet world), ``render`` (the camera),
``relations`` (what rests on or lies in what), ``scene`` (the generator,
with ``scene_blocks``, ``scene_hanoi``, ``scene_objects`` per domain,
``layout`` and ``clearance``: where things go, and the room the hand needs),
``instructions`` (wordings and their goals), ``truth`` (the checked
ground-truth problem).

Nothing in this package imports pybullet at module import time.
"""
