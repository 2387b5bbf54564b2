"""Where the shipped robots live and how a robot name resolves to an MJCF file.

A robot folder ``assets/<robot>/`` holds ``<robot>.xml`` (the robot only) and ``scene.xml`` (the
robot plus world, light, floor and cameras). A variant ``<robot>_<variant>.xml`` in the same folder
is loaded by the name ``<robot>_<variant>`` and comes with ``scene_<variant>.xml``.

Robots imported from other tools' published files (``cablesim.robots.catalogue``) live one level
down, in ``assets/imported/<robot>/``, and are found the same way.
"""

from __future__ import annotations

import os
from pathlib import Path

from cablesim.exceptions import CablesimError, RobotNotFound

__all__ = ["assets_dir", "available_robots", "resolve_robot", "robot_summary"]

#: the sub-folder of the asset folder that holds the imported robots' folders
IMPORTED = "imported"


def assets_dir() -> Path:
    """The asset folder: ``$CABLESIM_ASSETS`` if set, else ``assets/`` beside the package."""
    env = os.environ.get("CABLESIM_ASSETS")
    if env:
        return Path(env)
    return Path(__file__).resolve().parent.parent / "assets"


def _robot_folders(root: Path) -> list[Path]:
    """The robot folders: ``root/<robot>/`` and ``root/imported/<robot>/``."""
    if not root.is_dir():
        return []
    folders = sorted(p for p in root.iterdir() if p.is_dir() and p.name != IMPORTED)
    imported = root / IMPORTED
    if imported.is_dir():
        folders += sorted(p for p in imported.iterdir() if p.is_dir())
    return folders


def available_robots() -> list[str]:
    """Names of the shipped robots and their variants, sorted."""
    root = assets_dir()
    names: list[str] = []
    for folder in _robot_folders(root):
        for xml in sorted(folder.glob(f"{folder.name}*.xml")):
            names.append(xml.stem)
    return sorted(names)


def resolve_robot(name_or_path: str | os.PathLike[str], scene: bool = True) -> Path:
    """The MJCF file for a robot name (``"planar_elastic"``) or a path to an ``.xml`` file.

    Args:
        name_or_path: a shipped robot's name, a path to an MJCF file, or a robot description
            file (`.toml`, built into a cache on first use).
        scene: for a name, return the scene file (robot + world) rather than the robot-only file.

    Raises:
        RobotNotFound: with the list of known names.
    """
    text = os.fspath(name_or_path)
    path = Path(text)
    if path.suffix.lower() == ".toml":
        return _built_description(path, scene)
    if path.suffix.lower() == ".xml" or os.sep in text or "/" in text:
        if path.is_file():
            return path
        raise RobotNotFound(f"robot file not found: {text}")
    root = assets_dir()
    for folder in _robot_folders(root):
        if text == folder.name:
            candidate = folder / ("scene.xml" if scene else f"{text}.xml")
        elif text.startswith(folder.name + "_") and (folder / f"{text}.xml").is_file():
            variant = text[len(folder.name) + 1 :]
            candidate = folder / (f"scene_{variant}.xml" if scene else f"{text}.xml")
            if not candidate.is_file():
                candidate = folder / f"{text}.xml"
        else:
            continue
        if candidate.is_file():
            return candidate
    known = ", ".join(available_robots()) or "(none found in " + str(root) + ")"
    raise RobotNotFound(f"unknown robot {text!r}; known robots: {known}")


def _built_description(path: Path, scene: bool) -> Path:
    """The MJCF built from a robot description file (:func:`cablesim.robots.build.cache_build`,
    cached by the file's content): its scene, or its robot file."""
    from cablesim.exceptions import ModelError
    from cablesim.robots.build import cache_build

    if not path.is_file():
        raise RobotNotFound(f"robot description file not found: {path}")
    try:
        built = cache_build(path)
    except OSError as err:
        why = f"cannot write the built robot (set CABLESIM_CACHE): {err}"
        raise ModelError(f"{path}: {why}") from None
    except (CablesimError, ValueError) as err:
        raise ModelError(str(err) if str(path) in str(err) else f"{path}: {err}") from None
    return built if scene else built.parent / f"{built.parent.name}.xml"


def robot_summary(name: str) -> tuple[int, str]:
    """(cable count, motion pattern) of a shipped robot, read from its MJCF text (no compile):
    the ``cable_<i>`` tendons and the ``cablesim_task`` metadata."""
    import xml.etree.ElementTree as ET

    root = ET.parse(resolve_robot(name, scene=False)).getroot()
    cables = sum(1 for el in root.iter("spatial") if (el.get("name") or "").startswith("cable_"))
    task = next(
        (el.get("data", "") for el in root.iter("text") if el.get("name") == "cablesim_task"), ""
    )
    from cablesim.tasks import TASKS

    kind = TASKS.get(task)
    return cables, kind.motion if kind is not None else (task or "?")
