"""Your own controller by reference: ``module:attr`` or ``path/to/file.py:attr``.

``attr`` is a class or a factory called with no arguments; what it returns must have ``reset(info)``
and ``__call__(obs)`` (:class:`omnitwin.sim.api.Controller`). A file path is imported under a
module name of its own, so two files with the same name do not collide. Every failure is a
:class:`ControllerRefError` with one line saying what is wrong with the reference.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path

from omnitwin.scenario.schema import is_controller_reference as is_reference  # noqa: F401  (re-exported for the CLI)
from omnitwin.sim.api import Controller


class ControllerRefError(ValueError):
    """A --controller reference that cannot be loaded (the CLI: exit 2, one line)."""

    def __init__(self, ref: str, reason: str) -> None:
        super().__init__(f"--controller: {ref}: {reason}")
        self.ref, self.reason = ref, reason


def _module(ref: str, where: str):
    if where.endswith(".py") or "/" in where or "\\" in where:
        path = Path(where).expanduser().resolve()
        if not path.is_file():
            raise ControllerRefError(ref, f"no such file {where}")
        name = "omnitwin_controller_" + hashlib.sha256(str(path).encode()).hexdigest()[:12]
        if name in sys.modules:
            return sys.modules[name]
        spec = importlib.util.spec_from_file_location(name, path)
        if spec is None or spec.loader is None:
            raise ControllerRefError(ref, f"{where} cannot be imported as Python")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        try:
            spec.loader.exec_module(module)
        except BaseException:
            del sys.modules[name]
            raise
        return module
    return importlib.import_module(where)


def load_factory(ref: str) -> Callable[[], object]:
    """The class or factory ``ref`` names (module docstring)."""
    where, _, attr = ref.rpartition(":")
    if not where or not attr or not attr.isidentifier():
        raise ControllerRefError(ref, "expected module:attr or path/to/file.py:attr")
    try:
        module = _module(ref, where)
    except ControllerRefError:
        raise
    except Exception as exc:  # the user's module raised while it was imported: say what, in one line
        raise ControllerRefError(ref, f"importing {where} raised {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}".rstrip(": ")) from exc
    factory = getattr(module, attr, None)
    if factory is None:
        raise ControllerRefError(ref, f"{where} has no attribute {attr!r}")
    if not callable(factory):
        raise ControllerRefError(ref, f"{attr} is a {type(factory).__name__}, not a class or a factory")
    return factory


def make_controller(ref: str) -> Controller:
    """A fresh controller from ``ref``: the factory called with no arguments, checked for the protocol."""
    factory = load_factory(ref)
    try:
        controller = factory()
    except Exception as exc:
        raise ControllerRefError(ref, f"calling {ref.rpartition(':')[2]}() raised {type(exc).__name__}: {exc}") from exc
    if not isinstance(controller, Controller):
        raise ControllerRefError(ref, f"{type(controller).__name__} has no reset(info) and __call__(obs): not a Controller")
    return controller
