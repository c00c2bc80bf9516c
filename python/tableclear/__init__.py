"""tableclear from Python: perception, state, planning, reachability and the closed loop.

    import numpy as np, tableclear
    points, colors = tableclear.read_cloud("capture.pcd")
    seen = tableclear.perceive(points, camera_pose, colors=colors)
    state = tableclear.state(seen)
    plan = tableclear.plan(state)
    print(plan.status, plan.cost, plan.plan)

Frames: poses are 4 x 4 arrays (``camera_pose`` maps camera optical-frame points into the scene
frame: table top z = 0, z up). Units: metres. See docs/python.md for the whole API and
examples/python/ for a loop driven by a Python environment.
"""

import json as _json

from . import errors
from .errors import (Error, FileNotFound, InternalError, InvalidContent, MalformedFile,
                     OutputError, UsageError)
from ._tableclear import (Action, ActionCommand, ExecutionReport, Frame, HandEyeResult,
                          Intrinsics, Loop,
                          LoopOptions, Object, Perception, PerceptionOptions, Plan,
                          PlannerOptions, Reachability, Robot, Run, Scene, SceneObject,
                          SimEnvironment, State, StateOptions, Table, __version__, load_scene,
                          parse_scene, perceive, plan, random_scene, reach, read_cloud,
                          render_depth, waypoints, calibrate_hand_eye, read_image)
from . import _tableclear


def state(source, options=None, *, table=None, name=None):
    """The symbolic state (tableclear-state/1) of a Scene (its ground truth seen from above, as
    ``tableclear state SCENE``), of a Perception (what ``perceive`` found), or of a list of
    Objects on ``table``."""
    if isinstance(source, Scene):
        return _tableclear._state_from_scene(source, options, name)
    if isinstance(source, Perception):
        return _tableclear._state_from_objects(source.objects, source.table, options,
                                               name or "objects")
    if table is None:
        raise UsageError("state(objects): give the table (tableclear.Table) the objects are on")
    return _tableclear._state_from_objects(list(source), table, options, name or "objects")


def _document(self):
    """The object's JSON document as a dict (every field of its format)."""
    return _json.loads(self.to_json())


for _cls in (Perception, State, Plan):
    _cls.document = property(_document)
Scene.document = property(_document)

__all__ = [
    "Action", "ActionCommand", "Error", "ExecutionReport", "FileNotFound", "Frame",
    "HandEyeResult", "calibrate_hand_eye", "read_image",
    "InternalError", "Intrinsics", "InvalidContent", "Loop", "LoopOptions", "MalformedFile",
    "Object", "OutputError", "Perception", "PerceptionOptions", "Plan", "PlannerOptions",
    "Reachability", "Robot", "Run", "Scene", "SceneObject", "SimEnvironment", "State",
    "StateOptions", "Table", "UsageError", "__version__", "errors", "load_scene", "parse_scene",
    "perceive", "plan", "random_scene", "reach", "read_cloud", "render_depth", "state",
    "waypoints",
]
