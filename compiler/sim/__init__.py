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

Nothing in this package imports pybullet at module import time.
"""
