"""PickMILP from Python: robotic pick-and-place planned as one MILP, every plan verified.

    >>> import pickmilp
    >>> scene = pickmilp.preset("one-delivery")          # a dict in pickmilp-scene/1
    >>> plan = pickmilp.solve(scene, model="baseline", time_limit=30)
    >>> plan["status"], plan["verified"]
    ('optimal', True)
    >>> pickmilp.verify(scene, plan)["valid"]
    True

Scenes are dicts (the ``pickmilp-scene/1`` format, as ``json.load`` reads a scene file), JSON
text, or a path (``pathlib.Path``) to a scene file. Plans are dicts in ``pickmilp-plan/1``.
A bad scene raises :class:`SceneError` naming the field; a bad argument ``ValueError`` naming
the argument; a solve that finds no plan returns a plan whose ``status`` says why
(``infeasible``, ``time_limit`` …) and whose ``reasons`` explain it when the checks could tell.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Callable, Dict, List, Optional, Union

from . import _native
from ._errors import SceneError, SolverError

__all__ = [
    "SceneError",
    "SolverError",
    "SceneLike",
    "solve",
    "verify",
    "export_lp",
    "export_mps",
    "counts",
    "validate",
    "presets",
    "preset",
    "schema",
    "__version__",
]

__version__: str = _native.version()

#: A scene: a dict in ``pickmilp-scene/1``, its JSON text, or the path of a scene file.
SceneLike = Union[Dict[str, Any], str, "os.PathLike[str]"]

#: The models of the paper: ``baseline`` (Eqs. 4–30), ``hard`` (31–32) and ``hard-soft`` (33).
MODELS = ("baseline", "hard", "hard-soft")


def _non_finite(value: Any, path: str) -> Optional[str]:
    """The path of the first NaN or infinity in ``value`` (JSON has no word for them)."""
    if isinstance(value, float) and not math.isfinite(value):
        return path
    if isinstance(value, dict):
        for key, item in value.items():
            found = _non_finite(item, f"{path}.{key}" if path else str(key))
            if found:
                return found
    if isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            found = _non_finite(item, f"{path}[{i}]")
            if found:
                return found
    return None


def _scene_json(scene: SceneLike) -> str:
    if isinstance(scene, dict):
        bad = _non_finite(scene, "")
        if bad:
            raise SceneError(f"{bad}: must be a finite number", bad, "NonFinite")
        return json.dumps(scene)
    if isinstance(scene, str):
        return scene
    if isinstance(scene, os.PathLike):
        with open(scene, encoding="utf-8") as f:
            return f.read()
    raise TypeError(
        f"scene: expected a dict, JSON text or a path, not {type(scene).__name__}"
    )


def _plan_json(plan: Union[Dict[str, Any], str]) -> str:
    if isinstance(plan, dict):
        return json.dumps(plan)
    if isinstance(plan, str):
        return plan
    raise TypeError(f"plan: expected a dict or JSON text, not {type(plan).__name__}")


def solve(
    scene: SceneLike,
    *,
    model: str = "baseline",
    solver: str = "highs",
    time_limit: Optional[float] = None,
    fast: bool = True,
    threads: int = 1,
    on_progress: Optional[Callable[[Dict[str, Any]], None]] = None,
) -> Dict[str, Any]:
    """Plans ``scene`` and returns the plan (``pickmilp-plan/1``) as a dict.

    ``model`` is one of :data:`MODELS`; ``solver`` ``"highs"`` or ``"microlp"`` (pure Rust);
    ``time_limit`` the wall-clock budget of the whole call in seconds (``None``: none);
    ``fast`` the CLI's default exact mode (bounds, a constructive plan as the start, the
    horizon cut at its completion: the same optimum, sooner), ``False`` for the model as
    built; ``threads`` what the backend may use (1 keeps runs reproducible).
    ``on_progress`` is called with ``{"seconds", "objective", "bound", "nodes"}`` whenever
    the backend reports; an exception it raises is raised when the solve ends.

    The plan's ``verified`` is ``True`` only when the independent verifier accepted it;
    ``status`` is ``"optimal"`` only when proven. The GIL is released while solving.
    """
    if not isinstance(threads, int) or isinstance(threads, bool):
        raise TypeError("threads: expected an int")
    if time_limit is not None and not math.isfinite(time_limit):
        raise ValueError(f"time_limit: {time_limit} is not a finite number of seconds")
    args = {
        "model": model,
        "solver": solver,
        "time_limit": None if time_limit is None else float(time_limit),
        "fast": bool(fast),
        "threads": threads,
    }
    callback = None
    if on_progress is not None:
        report = on_progress

        def callback(text: str) -> None:
            report(json.loads(text))

    text = _native.solve(_scene_json(scene), json.dumps(args, allow_nan=False), callback)
    plan: Dict[str, Any] = json.loads(text)
    return plan


def verify(scene: SceneLike, plan: Union[Dict[str, Any], str]) -> Dict[str, Any]:
    """Checks ``plan`` against ``scene``'s geometry (never the MILP): start, workspace, speeds,
    grasps, releases, targets and every collision, step by step and between steps.

    Returns ``{"valid": bool, "violations": [{"t": step or None, "message": str}, …]}``.
    """
    violations: List[Dict[str, Any]] = json.loads(
        _native.verify(_scene_json(scene), _plan_json(plan))
    )
    return {"valid": not violations, "violations": violations}


def export_lp(scene: SceneLike, *, model: str = "hard", tightened: bool = False) -> str:
    """The model as built, as CPLEX LP text for any MILP solver; with ``tightened`` the fast
    mode's bounds applied over the whole horizon."""
    return _native.export_model(_scene_json(scene), model, tightened, "lp")


def export_mps(scene: SceneLike, *, model: str = "hard", tightened: bool = False) -> str:
    """The model as built, as free MPS text; see :func:`export_lp`."""
    return _native.export_model(_scene_json(scene), model, tightened, "mps")


def counts(scene: SceneLike, *, model: str = "baseline") -> Dict[str, Any]:
    """The size of the model as built: ``rows``, ``binaries``, ``continuous``, ``steps`` and,
    per equation group (keyed by the paper's equation number, ``"(18)"``), its ``rows``,
    ``binaries`` and ``continuous``."""
    result: Dict[str, Any] = json.loads(_native.counts(_scene_json(scene), model))
    return result


def validate(scene: SceneLike) -> Dict[str, Any]:
    """The scene validated, as a dict with the defaults filled in; :class:`SceneError` when
    it is invalid."""
    result: Dict[str, Any] = json.loads(_native.validate(_scene_json(scene)))
    return result


def presets() -> List[str]:
    """The names of the bundled scenes, the default first."""
    return [name for name, _ in _native.presets()]


def preset(name: str) -> Dict[str, Any]:
    """The bundled scene called ``name`` as a dict; ``KeyError`` naming the known ones."""
    for known, text in _native.presets():
        if known == name:
            scene: Dict[str, Any] = json.loads(text)
            return scene
    raise KeyError(f"no bundled scene {name!r}; the bundled scenes are {presets()}")


def schema(format: str) -> Dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the ``"scene"`` or ``"plan"`` format, generated from
    the types that read them: the structure only; :func:`validate` also checks the geometry."""
    result: Dict[str, Any] = json.loads(_native.schema(format))
    return result
