"""Your own controller by reference: ``module:attr`` or ``path/to/file.py:attr``.

``attr`` is a class or a factory called with no arguments; what it returns must have ``reset(info)``
and ``__call__(obs)`` (:class:`omnitwin.sim.api.Controller`). A file path is imported under a
module name of its own, so two files with the same name do not collide; a module is looked for in
the current folder too, as ``python -m`` does. No bytecode cache is written beside your file.
Every failure to load is a :class:`ControllerRefError` with one line saying what is wrong with the
reference; a controller loaded here that fails while it runs (it raises, exits, or returns an
action that is not one) is a :class:`ControllerError`, one line naming it too (the CLI: exit 2).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import sys
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path

from omnitwin.scenario.schema import is_controller_reference as is_reference  # noqa: F401  (re-exported for the CLI)
from omnitwin.sim.api import Controller


class ControllerRefError(ValueError):
    """A --controller reference that cannot be loaded (the CLI: exit 2, one line)."""

    def __init__(self, ref: str, reason: str) -> None:
        super().__init__(f"--controller: {ref}: {reason}")
        self.ref, self.reason = ref, reason


class ControllerError(ControllerRefError):
    """The controller a reference named failed while it ran (the CLI: exit 2, one line)."""


def _first_line(exc: BaseException) -> str:
    text = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


@contextmanager
def _importing():
    """While a user's module is imported: no bytecode beside it, and the current folder on the path."""
    saved, cwd = sys.dont_write_bytecode, os.getcwd()
    sys.dont_write_bytecode = True
    added = cwd not in sys.path and "" not in sys.path
    if added:
        sys.path.insert(0, cwd)
    try:
        yield
    finally:
        sys.dont_write_bytecode = saved
        if added and cwd in sys.path:
            sys.path.remove(cwd)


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
            with _importing():
                spec.loader.exec_module(module)
        except BaseException:
            del sys.modules[name]
            raise
        return module
    with _importing():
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
    except (Exception, SystemExit) as exc:  # the user's module raised (or exited) while it was imported: say what, in one line
        raise ControllerRefError(ref, f"importing {where} raised {_first_line(exc)}") from exc
    factory = getattr(module, attr, None)
    if factory is None:
        raise ControllerRefError(ref, f"{where} has no attribute {attr!r}")
    if not callable(factory):
        raise ControllerRefError(ref, f"{attr} is a {type(factory).__name__}, not a class or a factory")
    return factory


def make_controller(ref: str) -> NamedController:
    """A fresh controller from ``ref``: the factory called with no arguments, checked for the
    protocol, and named (:class:`NamedController`)."""
    factory = load_factory(ref)
    try:
        controller = factory()
    except (Exception, SystemExit) as exc:
        raise ControllerRefError(ref, f"calling {ref.rpartition(':')[2]}() raised {_first_line(exc)}") from exc
    if not isinstance(controller, Controller):
        raise ControllerRefError(ref, f"{type(controller).__name__} has no reset(info) and __call__(obs): not a Controller")
    return NamedController(controller, ref)


class NamedController:
    """A controller loaded by reference: its calls go through unchanged, and whatever it raises
    (an exception, or SystemExit) comes out as one :class:`ControllerError` naming it.
    ``controller`` is your object; other attributes are read from it."""

    def __init__(self, controller: Controller, ref: str) -> None:
        self.controller, self.ref = controller, ref

    def reset(self, info) -> None:
        try:
            self.controller.reset(info)
        except (Exception, SystemExit) as exc:
            raise ControllerError(self.ref, f"reset(info) raised {_first_line(exc)}") from exc

    def __call__(self, obs):
        try:
            return self.controller(obs)
        except (Exception, SystemExit) as exc:
            raise ControllerError(self.ref, f"__call__(obs) at t = {obs.time_s:.3f} s raised {_first_line(exc)}") from exc

    def failed_action(self, obs, exc: Exception) -> ControllerError:
        """The error for an action of this controller's that the run refused (an ActionError)."""
        return ControllerError(self.ref, f"its action at t = {obs.time_s:.3f} s: {exc}")

    def __getattr__(self, name: str):
        try:
            controller = self.__dict__["controller"]
        except KeyError:  # copy and pickle ask before __init__ ran
            raise AttributeError(name) from None
        return getattr(controller, name)
