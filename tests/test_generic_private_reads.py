"""No compiled builder reads a private attribute of another object.

The kernels take their parameters from public methods of the Python objects they replace
(``kernel_params()``, ``kernel_ids()``): a builder that reaches into ``controller._solver`` or
``robot._platform_dofs`` breaks silently when the class changes its internals. The test parses
every module of :mod:`cablesim.compiled` and lists each ``X._name`` read whose ``X`` is not
``self``/``cls`` (a class's own code) and not one of the few third-party handles below. The
modules that evaluate a run's records and reference with kernels of their own (the run
diagnostics and settling metrics, the pre-flight and initial-state checks, the workspace and
interference models: ``InterferenceModel.kernel_arguments()``) are held to the same.
"""

from __future__ import annotations

import ast
from pathlib import Path

import cablesim.compiled

COMPILED = Path(cablesim.compiled.__file__).parent
PACKAGE = COMPILED.parent
#: the modules around a run that hand other objects' arrays to numba kernels
ANALYSIS = (
    *(PACKAGE / name for name in ("diagnostics.py", "diagnostics_kernel.py", "evaluation.py")),
    *(PACKAGE / name for name in ("settling.py", "settling_kernel.py")),
    *sorted((PACKAGE / "checks").glob("*.py")),
    *sorted((PACKAGE / "workspace").glob("*.py")),
)

# Reads of private names that belong to other libraries, each with its reason:
ALLOWED = {
    # the MuJoCo bindings' address of the mjModel/mjData struct: the only way to hand the C
    # library's pointers to numba (cablesim.compiled.mjapi)
    "model._address",
    "data._address",
    # numba's cache locator list: the kernel cache stamp registers its locator there
    "caching.CacheImpl._locator_classes",
    # numba's dispatcher cache, read to load machine code without compiling (_cache.load_cached;
    # numba's version is bounded in pyproject and tests/test_numba_cache_api.py checks it)
    "dispatcher._cache",
    "dispatcher._cache_hits",
}


def _private_reads(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Attribute):
            continue
        attr = node.attr
        if not attr.startswith("_") or (attr.startswith("__") and attr.endswith("__")):
            continue
        base = ast.unparse(node.value)
        if base in ("self", "cls"):
            continue
        if f"{base}.{attr}" in ALLOWED:
            continue
        found.append(f"{path.name}:{node.lineno}: {base}.{attr}")
    return found


def test_the_check_finds_a_private_read(tmp_path: Path) -> None:
    """The detector itself: a builder reading ``controller._solver`` is reported, a method's
    own ``self._x`` and a dunder are not."""
    sample = tmp_path / "sample.py"
    sample.write_text(
        "def build(controller):\n"
        "    return controller._solver, controller.__class__\n"
        "class A:\n"
        "    def f(self):\n"
        "        return self._x\n",
        encoding="utf-8",
    )
    assert _private_reads(sample) == ["sample.py:2: controller._solver"]
    # a method's reach into an object it holds is another object's private name
    sample.write_text(
        "class D:\n    def f(self):\n        return self.interference._pulleys()\n",
        encoding="utf-8",
    )
    assert _private_reads(sample) == ["sample.py:3: self.interference._pulleys"]


def test_compiled_builders_read_no_private_attributes() -> None:
    files = sorted(COMPILED.glob("*.py"))
    assert files, COMPILED
    found = [hit for path in files for hit in _private_reads(path)]
    assert not found, "private attribute reads in cablesim/compiled:\n" + "\n".join(found)


def test_run_analysis_modules_read_no_private_attributes() -> None:
    assert all(path.is_file() for path in ANALYSIS), ANALYSIS
    found = [hit for path in ANALYSIS for hit in _private_reads(path)]
    assert not found, "private attribute reads around the run's kernels:\n" + "\n".join(found)
