"""numba caches the compiled kernels under one stamp of all kernel sources."""

from __future__ import annotations

from pathlib import Path

import pytest

import cablesim.compiled  # noqa: F401 - registers the locators
from cablesim.compiled import _cache
from cablesim.compiled.loop import run_block
from cablesim.compiled.tension import solve_distribution


def test_kernels_are_stamped_by_every_kernel_source() -> None:
    import numba

    # a NUMBA_CACHE_DIR (numba reads it into config.CACHE_DIR) is the folder used, stamped too
    expected = _cache._UserProvided if numba.config.CACHE_DIR else _cache._InTree | _cache._UserWide
    for kernel in (run_block, solve_distribution):
        locator = kernel._cache._impl._locator
        assert isinstance(locator, expected)
        assert locator.get_source_stamp() == _cache.source_stamp()


def test_the_stamp_follows_kernel_sources_and_ignores_the_python_side(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    package, control = tmp_path / "compiled", tmp_path / "control"
    package.mkdir()
    control.mkdir()
    (package / "loop.py").write_text("x = 1\n")
    (package / "program.py").write_text("y = 1\n")
    (control / "tension_solution.py").write_text("BOUND_TOL = 1e-6\n")
    monkeypatch.setattr(_cache, "_PACKAGE", package)
    monkeypatch.setattr(_cache, "_SOURCES", (package, control))

    def stamp() -> str:
        _cache.source_stamp.cache_clear()
        return _cache.source_stamp()

    try:
        first = stamp()
        (package / "program.py").write_text("y = 2\n")  # the Python side: no new stamp
        assert stamp() == first
        (control / "tension_solution.py").write_text("BOUND_TOL = 1e-7\n")
        second = stamp()
        assert second != first
        (package / "loop.py").write_text("x = 2\n")
        assert stamp() not in (first, second)
    finally:
        _cache.source_stamp.cache_clear()


def test_the_planar_models_that_kernels_compile_in_are_stamped() -> None:
    """The model functions of papers 000 and 001 live in :mod:`cablesim.analytic` and are
    compiled into the cable-space PD, computed-torque and plant kernels: their files are among
    the stamped sources, so that an edit there cannot leave stale machine code."""
    import inspect

    from cablesim.analytic import khosravi2011, trevisani2006

    stamped = {path.resolve() for path in _cache._SOURCE_FILES}
    for function in (
        khosravi2011.planar_cable_kinematics,
        trevisani2006.scara_dynamics_terms,
        trevisani2006.pulley_velocity,
    ):
        source = inspect.getsourcefile(function)
        assert source is not None and Path(source).resolve() in stamped, function.__name__


def test_the_interference_kernel_is_stamped_by_the_swivel_closed_form_too(
    tmp_path: Path,
) -> None:
    """check_block compiles in cablesim.robots.swivel.wheel_closed_form (through
    cablesim.compiled.swivel.swivel_exit): its cached machine code is stamped by those files
    (not by the loop's stamp, nor by its own file alone), and the stamp changes with them."""
    from cablesim.compiled import swivel as compiled_swivel
    from cablesim.robots import swivel
    from cablesim.workspace import interference_kernel

    locator = interference_kernel.check_block._cache._impl._locator
    files = tuple(
        Path(f).resolve()
        for f in (interference_kernel.__file__, swivel.__file__, compiled_swivel.__file__)
    )
    assert locator.get_source_stamp() == _cache.files_stamp(files)
    assert locator.get_source_stamp() != _cache.source_stamp()

    kernel, inlined = tmp_path / "kernel.py", tmp_path / "law.py"
    kernel.write_text("x = 1\n")
    inlined.write_text("y = 1\n")
    try:
        first = _cache.files_stamp((kernel, inlined))
        inlined.write_text("y = 2\n")
        _cache.files_stamp.cache_clear()
        assert _cache.files_stamp((kernel, inlined)) != first
    finally:
        _cache.files_stamp.cache_clear()


def test_the_loop_is_stamped_by_the_spatial_platform_model() -> None:
    """The decentralised PD's kernel (and the KNTU plant's state kernel) compile in the platform
    model's functions of cablesim.bridges.spatial_platform: its file is one of the sources of the
    loop's stamp, so an edit there recompiles them."""
    from cablesim.bridges import spatial_platform

    sources = {p.resolve() for p in _cache._SOURCE_FILES}
    assert Path(spatial_platform.__file__).resolve() in sources
