"""Plug-ins: controllers, trajectories and tension-distribution methods by name, each registered
by one entry.

A scenario names a controller in ``[controller] type`` and a trajectory in ``[trajectory] type``;
the name is looked up here. Each entry says everything cablesim needs to know of the plug-in:

- ``config``: a pydantic model of its scenario table (``type`` included). Scenario validation
  uses it, so a plug-in's fields are checked and reported (``FILE:LINE: controller.kp: ...``)
  like the built-ins'.
- ``factory``: builds the object from the validated table (without ``type``) — for a controller
  ``factory(config: dict, robot) -> Controller`` (a class with ``from_config`` is also accepted),
  for a trajectory ``factory(**fields) -> Trajectory`` (a class is a factory).
- ``kernel`` (optional): ``kernel(obj) -> CompiledController | CompiledTrajectory | None``, the
  object as a numba kernel for the compiled loop (``docs/extending.md``, "Kernel protocol").
  Without one, a run with this plug-in takes the Python loop and its summary says why.
- controllers only: ``drives`` and ``tasks`` it suits (``None``: any), its ``input_kind``
  (``"motor_torque"``, ``"cable_tension"`` or ``None`` for either) and an optional
  ``check(config, facts) -> [(field path, reason), ...]`` for the checks that need the robot
  (a list's length against the number of cables, ...).
- tension methods (``[controller.tension] method``, :func:`register_tension_method`): the
  ``factory`` is the solver class (``cablesim.tension.TensionMethod``), ``family`` says which
  problem it solves (``"qp"``, ``"lp"`` or ``"pinv"``: bounded optimum or unbounded minimum
  norm), and the optional ``kernel`` is the method's own numba kernel, which the built-in
  controllers' compiled kernels call (or, for the built-ins, ``kernel(options) -> int | None``,
  its code in ``cablesim.compiled.tension.solve_distribution``). They have no config model:
  their options are the ``[controller.tension]`` fields.

``config``, ``factory``, ``kernel`` and ``check`` may be given as ``"module:attribute"`` strings:
the module is imported on first use, so a scenario that does not name a plug-in never imports
it. Plug-ins from outside cablesim arrive in three ways: :func:`register_controller` /
:func:`register_trajectory` calls in user code, a ``--plugin FILE.py`` (or module name) on the
command line (:func:`load_plugin`), and the entry-point groups ``cablesim.controllers``,
``cablesim.trajectories`` and ``cablesim.tension_methods`` of installed packages (each entry
point names a module to import, or a callable to call, that registers its plug-ins). Cable drives
(:mod:`cablesim.drives`) arrive the same three ways: ``register_drive``, ``--plugin`` and the
group ``cablesim.drives``.

This module imports neither MuJoCo nor numpy.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TypeVar, get_args

from cablesim.exceptions import CablesimError

__all__ = [
    "CONTROLLER_GROUP",
    "DRIVE_GROUP",
    "INPUT_KINDS",
    "TENSION_FAMILIES",
    "TENSION_METHOD_GROUP",
    "TRAJECTORY_GROUP",
    "ControllerEntry",
    "ControllerUnavailable",
    "PluginError",
    "Registry",
    "TensionMethodEntry",
    "TensionMethodUnavailable",
    "TrajectoryEntry",
    "TrajectoryUnavailable",
    "controllers",
    "load_entry_points",
    "load_plugin",
    "load_plugins",
    "loaded_plugins",
    "register_controller",
    "register_tension_method",
    "register_trajectory",
    "tension_methods",
    "trajectories",
]

#: entry-point groups of installed packages that add plug-ins
CONTROLLER_GROUP = "cablesim.controllers"
TRAJECTORY_GROUP = "cablesim.trajectories"
TENSION_METHOD_GROUP = "cablesim.tension_methods"
#: installed packages' cable drives (:mod:`cablesim.drives`), read when a drive name is missing
DRIVE_GROUP = "cablesim.drives"
#: what a controller's command is: motor torques [N·m] or cable tensions [N]
INPUT_KINDS = ("motor_torque", "cable_tension")
#: what a tension method solves: the QP or the LP within the bounds, or the unbounded
#: minimum-norm tensions (pseudo-inverse plus a null-space term), which the controller checks
TENSION_FAMILIES = ("qp", "lp", "pinv")


class PluginError(CablesimError):
    """A plug-in cannot be loaded or registered, or a name is not registered."""


class ControllerUnavailable(PluginError):
    """A controller name is unknown, or its module cannot be imported."""


class TrajectoryUnavailable(PluginError):
    """A trajectory name is unknown, or its module cannot be imported."""


class TensionMethodUnavailable(PluginError):
    """A tension method name is unknown, or its module cannot be imported."""


def _resolve(ref: Any, what: str, error: type[PluginError] = PluginError) -> Any:
    """``ref`` itself, or the attribute a ``"module:attribute"`` string names."""
    if not isinstance(ref, str):
        return ref
    module_name, _, attr = ref.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as err:
        if err.name is not None and module_name.startswith(err.name):
            raise error(f"{what} is not available (module {module_name} is missing)") from None
        raise
    value: Any = module
    for part in attr.split(".") if attr else ():
        value = getattr(value, part, None)
        if value is None:
            raise error(f"{what} is not available ({module_name} has no {attr})")
    return value


@dataclass
class _Entry:
    name: str
    config: Any
    factory: Any
    kernel: Any = None
    summary: str = ""
    source: str = "cablesim"
    """where the entry came from: "cablesim", a plug-in file or module, an entry point"""
    _cache: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def _get(self, key: str) -> Any:
        if key not in self._cache:
            self._cache[key] = _resolve(getattr(self, key), f"{self.kind} {self.name}", self.error)
        return self._cache[key]

    kind = "plug-in"
    error: type[PluginError] = PluginError

    @property
    def config_model(self) -> Any:
        """The pydantic model of the scenario table (``type`` included)."""
        model = self._get("config")
        if isinstance(self.config, str) and "checked" not in self._cache:
            _check_model(self, model)
            self._cache["checked"] = True
        return model

    @property
    def build(self) -> Callable[..., Any]:
        """The factory (see the module docstring)."""
        return self._get("factory")

    @property
    def kernel_builder(self) -> Callable[[Any], Any] | None:
        """``kernel(obj) -> Compiled… | None``, or ``None`` when the plug-in has no kernel."""
        return self._get("kernel") if self.kernel is not None else None


@dataclass
class ControllerEntry(_Entry):
    """One registered controller (see the module docstring for the fields)."""

    drives: tuple[str, ...] | None = None
    tasks: tuple[str, ...] | None = None
    input_kind: str | None = None
    check: Any = None
    kind = "controller"
    error = ControllerUnavailable

    @property
    def check_function(self) -> Callable[[Any, Any], Iterable[tuple[Sequence[Any], str]]] | None:
        """``check(config, facts)``, or ``None``."""
        return self._get("check") if self.check is not None else None

    def fits(self, drive: str, task: str) -> str | None:
        """Why this controller does not suit a ``drive`` robot of kind ``task`` (None: it does)."""
        want_kind = None
        if self.input_kind is not None:
            from cablesim.drives import find_drive

            known = find_drive(drive)
            want_kind = known.input_kind if known is not None else None
        drives_ok = self.drives is None or drive in self.drives
        tasks_ok = self.tasks is None or task in self.tasks
        if drives_ok and tasks_ok and (want_kind is None or want_kind == self.input_kind):
            return None
        if not (drives_ok and tasks_ok):
            drives = " or ".join(self.drives) if self.drives else "any"
            tasks = " or ".join(self.tasks) if self.tasks else "any task"
            return f"{self.name} drives {drives} robots ({tasks}); this one is {drive} ({task})"
        return f"{self.name} commands {self.input_kind}, but a {drive} drive takes {want_kind}"

    def make(self, config: dict[str, Any], robot: Any) -> Any:
        """The controller for ``robot`` from the validated table ``config`` (without ``type``)."""
        build = self.build
        from_config = getattr(build, "from_config", None)
        if from_config is not None:
            return from_config(config, robot)
        return build(config, robot)


@dataclass
class TrajectoryEntry(_Entry):
    """One registered trajectory (see the module docstring for the fields)."""

    kind = "trajectory"
    error = TrajectoryUnavailable

    def make(self, fields: dict[str, Any]) -> Any:
        """The trajectory from the validated fields (without ``type``)."""
        return self.build(**fields)


@dataclass
class TensionMethodEntry(_Entry):
    """One registered tension-distribution method (see the module docstring)."""

    family: str = "qp"
    kind = "tension method"
    error = TensionMethodUnavailable

    def make(self, options: Any, n_cables: int, n_dof: int, **targets: Any) -> Any:
        """The method's solver for ``n_cables`` cables and ``n_dof`` task DOF with ``options``
        (a ``TensionOptions``); ``targets`` (``t_min``, ``t_max``, ``t_ref``, ``cost``) override
        the options' bounds and target for this controller. Its ``family`` attribute is set to
        the entry's."""
        method = self.build(options, n_cables, n_dof, **targets)
        method.family = self.family
        return method

    def kernel_code(self, options: Any) -> int | None:
        """The method's code in the compiled distribution for ``options``, or ``None`` where
        the compiled loop has no kernel for it (the run then takes the Python loop). A method
        with its own kernel (:meth:`own_kernel`) has the QP's code 0 (the compiled QP runs where
        the kernel finds no tensions, as :class:`cablesim.tension.kernel.KernelTensions` does in
        Python), for the ``"qp"`` family and the DAQP backend; other families have none."""
        code = self.kernel_builder
        if code is None:
            return None
        if self.own_kernel() is not None:
            bounded = self.family == "qp" and options.solver == "daqp"
            return TENSION_FAMILIES.index("qp") if bounded else None
        return code(options)

    def own_kernel(self) -> Any:
        """The method's own ``@numba.njit`` kernel ``(W, w, t_min, t_max, t_out) -> int`` (the
        entry's ``kernel`` is one), or ``None`` (a builtin's code builder, or no kernel)."""
        kernel = self.kernel_builder
        return kernel if getattr(kernel, "py_func", None) is not None else None


E = TypeVar("E", bound=_Entry)


def _check_config(entry: _Entry) -> None:
    """A config model given as an object must have a ``type`` field that takes the name (one
    given as a string is checked when first imported; a tension method has none)."""
    if entry.config is not None and not isinstance(entry.config, str):
        _check_model(entry, entry.config)


def _check_model(entry: _Entry, config: Any) -> None:
    fields = getattr(config, "model_fields", None)
    if not isinstance(fields, dict) or "type" not in fields:
        raise PluginError(
            f"{entry.kind} {entry.name!r}: the config model needs a pydantic field "
            f'type: Literal["{entry.name}"] = "{entry.name}"'
        )
    allowed = get_args(fields["type"].annotation)
    if allowed and entry.name not in allowed:
        raise PluginError(
            f"{entry.kind} {entry.name!r}: the config model's type field takes "
            f"{list(allowed)}, not {entry.name!r}"
        )


class Registry(Generic[E]):
    """Entries by name, with the entry points of ``group`` loaded on first lookup."""

    def __init__(
        self, what: str, group: str, builtins: str, error: type[PluginError] = PluginError
    ) -> None:
        self.what = what
        self.error = error
        self.group = group
        self._builtins = builtins
        self._entries: dict[str, E] = {}
        self._loaded = False

    def load(self) -> None:
        """Register the built-ins and the installed packages' entry points (done on first
        lookup; call it to see an entry point's failure early).

        Raises:
            PluginError: an entry point fails to load.
        """
        self._load()

    def _load(self) -> None:
        if self._loaded:
            return
        self._loaded = True
        importlib.import_module(self._builtins)  # registers the built-ins
        load_entry_points(self.group)

    def add(self, entry: E, replace: bool = False) -> E:
        """Register ``entry``; a name that is taken needs ``replace=True``."""
        self._load()
        if not isinstance(entry.name, str) or not entry.name.isidentifier():
            raise PluginError(f"a {self.what} name must be an identifier, got {entry.name!r}")
        _check_config(entry)
        old = self._entries.get(entry.name)
        if old is not None and not replace and old != entry:
            raise PluginError(
                f"{self.what} {entry.name!r} is registered already (by {old.source}); pass "
                "replace=True to replace it"
            )
        self._entries[entry.name] = entry
        return entry

    def get(self, name: str) -> E:
        """The entry of ``name``.

        Raises:
            PluginError: no such name (the message lists the registered ones).
        """
        self._load()
        entry = self._entries.get(name)
        if entry is None:
            raise self.error(f"unknown {self.what} {name!r}; {self.known()}")
        return entry

    def known(self) -> str:
        """``"registered: a, b, c (add your own with --plugin FILE.py)"``."""
        return f"registered: {', '.join(self)} (add your own with --plugin FILE.py)"

    def __contains__(self, name: object) -> bool:
        self._load()
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        self._load()
        return iter(list(self._entries))

    def __len__(self) -> int:
        self._load()
        return len(self._entries)

    def entry_for(self, obj: Any) -> E | None:
        """The entry whose factory is ``obj``'s class (exactly: a subclass may compute something
        else), without importing any other entry's module; ``None`` if none."""
        self._load()
        cls = type(obj)
        ref = f"{cls.__module__}:{cls.__qualname__}"
        for entry in self._entries.values():
            if entry.factory is cls or entry.factory == ref:
                return entry
        return None

    def remove(self, name: str) -> None:
        """Forget ``name`` (tests and interactive sessions)."""
        self._entries.pop(name, None)


controllers: Registry[ControllerEntry] = Registry(
    "controller", CONTROLLER_GROUP, "cablesim.control.registry", ControllerUnavailable
)
trajectories: Registry[TrajectoryEntry] = Registry(
    "trajectory", TRAJECTORY_GROUP, "cablesim.trajectories.factory", TrajectoryUnavailable
)
tension_methods: Registry[TensionMethodEntry] = Registry(
    "tension method", TENSION_METHOD_GROUP, "cablesim.tension.registry", TensionMethodUnavailable
)


def _source() -> str:
    return _LOADING[-1] if _LOADING else "cablesim"


def register_controller(
    name: str,
    *,
    config: Any,
    factory: Any,
    kernel: Any = None,
    drives: Sequence[str] | None = None,
    tasks: Sequence[str] | None = None,
    input_kind: str | None = None,
    check: Any = None,
    summary: str = "",
    replace: bool = False,
) -> ControllerEntry:
    """Register a controller under ``name`` (what ``[controller] type`` says).

    Args:
        name: an identifier.
        config: pydantic model of the ``[controller]`` table, with a ``type`` field.
        factory: ``factory(config: dict, robot) -> Controller``, or a class with
            ``from_config(config, robot)``.
        kernel: optional ``kernel(controller) -> CompiledController | None``.
        drives: the names of the robot drives it suits (registered drives,
            :func:`cablesim.drives.drive_names`); ``None``: any.
        tasks: the task kinds it suits (``cablesim.tasks``: ``"planar"``,
            ``"planar_translational"``, ``"spatial"``, ``"spatial_translational"``); ``None``: any.
        input_kind: ``"motor_torque"``, ``"cable_tension"`` or ``None`` (it follows the drive).
        check: optional ``check(config, facts) -> [(path, reason), ...]``, checks of the
            validated table against the robot (:class:`cablesim.scenario.RobotFacts`); paths are
            relative to ``[controller]``.
        summary: one line for listings.
        replace: replace an entry of the same name.

    Returns:
        the entry.

    Raises:
        PluginError: a bad name or input kind, or the name is taken.
    """
    if input_kind is not None and input_kind not in INPUT_KINDS:
        raise PluginError(f"input_kind must be one of {INPUT_KINDS} or None, got {input_kind!r}")
    entry = ControllerEntry(
        name,
        config,
        factory,
        kernel,
        summary,
        _source(),
        drives=tuple(drives) if drives is not None else None,
        tasks=tuple(tasks) if tasks is not None else None,
        input_kind=input_kind,
        check=check,
    )
    return controllers.add(entry, replace)


def register_trajectory(
    name: str,
    *,
    config: Any,
    factory: Any,
    kernel: Any = None,
    summary: str = "",
    replace: bool = False,
) -> TrajectoryEntry:
    """Register a trajectory under ``name`` (what ``[trajectory] type`` says).

    Args:
        name: an identifier.
        config: pydantic model of the ``[trajectory]`` table, with a ``type`` field; its other
            fields are the factory's keyword arguments.
        factory: ``factory(**fields) -> Trajectory`` (a class is a factory).
        kernel: optional ``kernel(trajectory) -> CompiledTrajectory | None``.
        summary: one line for listings.
        replace: replace an entry of the same name.

    Raises:
        PluginError: a bad name, or the name is taken.
    """
    entry = TrajectoryEntry(name, config, factory, kernel, summary, _source())
    return trajectories.add(entry, replace)


def register_tension_method(
    name: str,
    *,
    factory: Any,
    family: str,
    kernel: Any = None,
    summary: str = "",
    replace: bool = False,
) -> TensionMethodEntry:
    """Register a tension-distribution method under ``name`` (what ``[controller.tension]
    method`` says).

    Args:
        name: an identifier.
        factory: ``factory(options, n_cables, n_dof, *, t_min=None, t_max=None, t_ref=None,
            cost=None)`` returning a ``cablesim.tension.TensionMethod`` (its ``solve(W, w,
            t_min=None, t_max=None) -> TensionSolution``); a subclass is such a factory.
        family: ``"qp"`` or ``"lp"`` (its tensions keep the bounds; a wrench out of reach goes
            to the options' fallback) or ``"pinv"`` (unbounded minimum-norm tensions, which the
            controller checks against its bounds).
        kernel: optional: the method's own ``@numba.njit`` kernel ``kernel(W, w, t_min, t_max,
            t_out) -> int`` (W (n, m), w (n,) [N, N·m], this step's bounds (m,) [N]; it writes
            the tensions [N] into ``t_out`` (m,) and returns 0 where they meet the wrench within
            the bounds, else nonzero: the family's compiled QP or LP then solves, with the
            options' fallback; the ``"qp"`` family, DAQP backend), which the built-in
            controllers' compiled kernels call (``docs/extending.md``, "Adding a tension
            method"); or ``kernel(options) -> int | None``, a built-in method's code in the
            compiled distribution (``cablesim.compiled.tension``). Without one a controller
            using the method runs in the Python loop.
        summary: one line for listings.
        replace: replace an entry of the same name.

    Raises:
        PluginError: a bad name or family, or the name is taken.
    """
    if family not in TENSION_FAMILIES:
        raise PluginError(f"family must be one of {TENSION_FAMILIES}, got {family!r}")
    entry = TensionMethodEntry(name, None, factory, kernel, summary, _source(), family=family)
    return tension_methods.add(entry, replace)


# ------------------------------------------------------------------------------ loading code
_LOADING: list[str] = []
_LOADED: dict[str, Any] = {}


def load_entry_points(group: str) -> None:
    """Load every entry point of ``group`` that installed packages declare: import the module
    it names, or call the callable (either registers the package's plug-ins).

    Raises:
        PluginError: an entry point fails to load (the message holds the exception).
    """
    from importlib.metadata import entry_points

    for point in entry_points(group=group):
        try:
            value = point.load()
            if callable(value) and not isinstance(value, type(sys)):
                value()
        except Exception as err:
            raise PluginError(
                f"entry point {point.name} = {point.value} ({group}) failed to load: "
                f"{type(err).__name__}: {err}"
            ) from None


def load_plugin(spec: str | Path) -> Any:
    """Import the plug-in ``spec``: a Python file (``my_controller.py``) or a module name
    (``my_package.controllers``); importing it registers what it defines. Loading the same
    plug-in again does nothing.

    Returns:
        the imported module.

    Raises:
        PluginError: the file or module is missing, or importing it fails (the message holds the
            exception, without a traceback).
    """
    text = str(spec)
    path = Path(text).expanduser()
    is_file = text.endswith(".py") or path.is_file()
    key = str(path.resolve()) if is_file else text
    if key in _LOADED:
        return _LOADED[key]
    _LOADING.append(text)
    try:
        if is_file:
            if not path.is_file():
                raise PluginError(f"--plugin {text}: no such file")
            name = f"cablesim_plugin_{path.stem}"
            module_spec = importlib.util.spec_from_file_location(name, path)
            if module_spec is None or module_spec.loader is None:
                raise PluginError(f"--plugin {text}: not a Python file")
            module = importlib.util.module_from_spec(module_spec)
            sys.modules[name] = module
            try:
                module_spec.loader.exec_module(module)
            except BaseException:
                sys.modules.pop(name, None)
                raise
        else:
            module = importlib.import_module(text)
    except PluginError:
        raise
    except ModuleNotFoundError as err:
        if err.name == text or text.startswith(f"{err.name}."):
            raise PluginError(
                f"--plugin {text}: no such file or module (give a .py file or an importable "
                "module name)"
            ) from None
        raise PluginError(f"--plugin {text}: {type(err).__name__}: {err}") from None
    except Exception as err:
        raise PluginError(f"--plugin {text}: {type(err).__name__}: {err}") from None
    finally:
        _LOADING.pop()
    _LOADED[key] = module
    return module


def load_plugins(specs: Iterable[str | Path] | None) -> None:
    """:func:`load_plugin` each of ``specs`` in order (``None``: nothing)."""
    for spec in specs or ():
        load_plugin(spec)


def loaded_plugins() -> list[str]:
    """The plug-ins :func:`load_plugin` has loaded, as given (files as absolute paths), in
    order: what a worker process loads to see the same registries."""
    return list(_LOADED)
