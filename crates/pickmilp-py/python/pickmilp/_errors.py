"""The package's exceptions, raised by the native module (``pickmilp._native``)."""

from __future__ import annotations


class SceneError(ValueError):
    """The scene is invalid: ``field`` is the path of the offending field (``$`` for the
    whole document, ``deliveries[1].size`` for one value), ``kind`` the kind of problem
    (``Overlap``, ``OutsideWorkspace``, ``Syntax``, …) and ``reason`` the reason in words."""

    def __init__(self, reason: str, field: str, kind: str) -> None:
        super().__init__(reason)
        self.reason = reason
        self.field = field
        self.kind = kind

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (type(self), (self.reason, self.field, self.kind))


class SolverError(RuntimeError):
    """The backend could not run (not a solve that found no plan: that is a plan whose
    ``status`` says so)."""
