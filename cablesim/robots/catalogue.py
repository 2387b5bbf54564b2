"""The shipped robots imported from CASPR and WireX: which source file, which options, and the
rebuild of every one of them.

Each entry names a source under ``robots/sources/`` (the published model files, kept with their
licences) and the options the import needs (a cable set, a home pose where the source has none
or its own is not wrench-feasible). :func:`build_catalogue` writes ``robots/imported/<name>.toml``
(the description) and builds ``assets/imported/<name>/`` (``<name>.xml``, ``scene.xml``,
``README.md``), where ``cablesim robots`` and ``Robot.load(name)`` find them
(:mod:`cablesim.assets`). ``python -m cablesim.robots.catalogue`` rebuilds them all.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "CATALOGUE",
    "NOT_SHIPPED",
    "CatalogueEntry",
    "build_catalogue",
    "compare_sources",
    "comparison_table",
    "import_entry",
    "index_text",
    "source_of",
]

REPO = Path(__file__).resolve().parent.parent.parent


@dataclass(frozen=True)
class CatalogueEntry:
    """One shipped imported robot."""

    name: str
    tool: str
    """``caspr`` or ``wirex``"""
    source: str
    """the model folder (CASPR) or ``.wcrfx`` file (WireX), relative to ``robots/sources``"""
    cable_set: str | None = None
    home: tuple[float, ...] | None = None
    """home position [m] where the source has none (WireX) or its own is not wrench-feasible"""
    why_home: str = ""
    home_z: float | None = None
    """home height [m] above the anchors' box centre in x, y (WireX files, which have no home)"""


CATALOGUE: tuple[CatalogueEntry, ...] = (
    CatalogueEntry("caspr_acrobot", "caspr", "caspr/ACROBOT"),
    CatalogueEntry("caspr_cable_robot_simulator", "caspr", "caspr/The_Cable_Robot_Simulator"),
    CatalogueEntry("caspr_caroca", "caspr", "caspr/CAROCA"),
    CatalogueEntry(
        "caspr_caroca_pulleys", "caspr", "caspr/CAROCA", cable_set="with_rotating_pulleys"
    ),
    CatalogueEntry("caspr_cogiro", "caspr", "caspr/CoGiRo"),
    CatalogueEntry(
        "caspr_fast",
        "caspr",
        "caspr/FAST",
        home=(0.0, 0.0, 180.0),
        why_home="the source's q_initial z = 100 m is not wrench-feasible within its force "
        "limits (120 … 1200 kN: even the least tensions lift more than the cabin's weight)",
    ),
    CatalogueEntry("caspr_ipanema_1", "caspr", "caspr/IPAnema_1"),
    CatalogueEntry("caspr_ipanema_2", "caspr", "caspr/IPAnema_2"),
    CatalogueEntry("caspr_kntu_planar", "caspr", "caspr/KNTU_planar"),
    CatalogueEntry("caspr_macarm", "caspr", "caspr/MACARM"),
    CatalogueEntry("caspr_nist_robocrane", "caspr", "caspr/NIST_ROBOCRANE"),
    CatalogueEntry("caspr_segesta", "caspr", "caspr/SEGESTA"),
    CatalogueEntry("caspr_vsd_2dof_linear", "caspr", "caspr/2_DoF_VSD", cable_set="basic_linear"),
    CatalogueEntry("wirex_copacabana_handling", "wirex", "wirex/COPacabana_Handling.wcrfx"),
    CatalogueEntry("wirex_copacabana_inspection", "wirex", "wirex/COPacabana_Inspection.wcrfx"),
    CatalogueEntry(
        "wirex_cogiro",
        "wirex",
        "wirex/CoGiRo.wcrfx",
        home=(0.0, 0.0, 2.0),
        why_home="the anchors' box centre is at the anchors' height (a suspended robot); "
        "CASPR's CoGiRo home height",
    ),
    CatalogueEntry("wirex_endlessz", "wirex", "wirex/EndlessZ-PaperIAK2013.wcrfx"),
    CatalogueEntry(
        "wirex_expo2015_lucia",
        "wirex",
        "wirex/EXPO2015_Lucia.wcrfx",
        home_z=2.5,
        why_home="the anchors' box centre puts the platform among the anchors (a suspended "
        "robot): the box centre in x, y, lowered",
    ),
    CatalogueEntry(
        "wirex_expo2015_roberto",
        "wirex",
        "wirex/EXPO2015_Roberto.wcrfx",
        home_z=3.0,
        why_home="the anchors' box centre puts the platform among the anchors (a suspended "
        "robot): the box centre in x, y, lowered",
    ),
    CatalogueEntry(
        "wirex_expoleft",
        "wirex",
        "wirex/ExpoLeft.wcrfx",
        home_z=4.5,
        why_home="the anchors' box centre puts the platform among the anchors (a suspended "
        "robot): the box centre in x, y, lowered",
    ),
    CatalogueEntry(
        "wirex_exporight",
        "wirex",
        "wirex/ExpoRight.wcrfx",
        home_z=4.5,
        why_home="the anchors' box centre puts the platform among the anchors (a suspended "
        "robot): the box centre in x, y, lowered",
    ),
    CatalogueEntry(
        "wirex_hrpcables",
        "wirex",
        "wirex/HRPCables.wcrfx",
        home=(0.0, 0.0, 1.2),
        why_home="the anchors' box centre is at the anchors' height (a suspended robot)",
    ),
    CatalogueEntry("wirex_ipanema", "wirex", "wirex/IPAnema.wcrfx"),
    CatalogueEntry("wirex_ipanema2", "wirex", "wirex/IPAnema2.wcrfx"),
    CatalogueEntry("wirex_macarm", "wirex", "wirex/MACARM.wcrfx"),
    CatalogueEntry("wirex_wdpss", "wirex", "wirex/WDPSS.wcrfx"),
)

#: source → why it is not shipped (only the files of shipped or compared robots are kept under
#: robots/sources; the others are named by their path in the tool's repository)
NOT_SHIPPED: dict[str, str] = {
    "caspr/2_DoF_VSD (default cable set 'basic')": "variable-stiffness cables "
    "(<cable_vsd_torsion_spring>); its 'basic_linear' set is shipped",
    "CASPR data/model_config/models/SCDM/planar_manipulators/Passive_springs_planar": "joint "
    "PLANAR_YZ and passive spring cables",
    "CASPR data/model_config/models/SCDM/spherical_manipulators/myorob_shoulder": "a spherical "
    "joint (S_EULER_XYZ)",
    "WireX config/robots/2DIPAnema2.wcrfx": "4 cables for a 3R3T platform (the file's motion "
    "pattern)",
    "WireX config/robots/CableMasterRobot.wcrfx": "7 cables: no wrench-feasible home found on "
    "the vertical line through the frame's centre within the file's limits (40 … 1000 N, "
    "25 kg)",
    "wirex/Segesta.wcrfx": "no wrench-feasible home found on the vertical line through the "
    "frame's centre (40 … 1000 N with WireLib's default 25 kg platform); CASPR's SEGESTA is "
    "shipped",
}


def source_of(name: str) -> str:
    """Where a shipped robot comes from: ``CASPR: <source>`` / ``WireX: <source>`` for the
    catalogue's robots, ``cablesim`` (hand-written) otherwise."""
    for entry in CATALOGUE:
        if entry.name == name:
            tool = {"caspr": "CASPR", "wirex": "WireX"}[entry.tool]
            extra = f" (cable set {entry.cable_set})" if entry.cable_set else ""
            return f"{tool}: robots/sources/{entry.source}{extra}"
    return "cablesim"


def sources_dir() -> Path:
    """``robots/sources`` of the repository."""
    return REPO / "robots" / "sources"


def import_entry(entry: CatalogueEntry) -> object:
    """The :class:`~cablesim.robots.importer.ImportedRobot` of a catalogue entry."""
    from cablesim.robots.caspr import import_caspr
    from cablesim.robots.wirex import import_wirex

    path = sources_dir() / entry.source
    if entry.tool == "caspr":
        imported = import_caspr(path, cable_set=entry.cable_set, name=entry.name)
        if entry.home is not None:
            imported.mapping["home"]["position"] = list(entry.home)
            imported.choices.append(f"home position {list(entry.home)} m: {entry.why_home}")
    else:
        home = list(entry.home) if entry.home else None
        if entry.home_z is not None:
            anchors = [c["anchor"] for c in import_wirex(path).mapping["cable"]]
            home = [
                round(0.5 * (min(a[k] for a in anchors) + max(a[k] for a in anchors)), 6)
                for k in range(2)
            ] + [entry.home_z]
        imported = import_wirex(path, name=entry.name, home=home)
        if entry.why_home:
            imported.choices.append(f"why this home: {entry.why_home}")
    return imported


def build_catalogue(
    names: list[str] | None = None,
    robots_dir: str | os.PathLike[str] | None = None,
    assets: str | os.PathLike[str] | None = None,
) -> list[Path]:
    """Import and build the catalogue (or the entries ``names``); returns the robot files.

    Args:
        names: which entries (default all).
        robots_dir: where the descriptions go (default ``robots/imported``).
        assets: where the built robots go (default ``assets/imported``).
    """
    rdir = Path(robots_dir) if robots_dir else Path("robots") / "imported"
    adir = Path(assets) if assets else Path("assets") / "imported"
    out: list[Path] = []
    here = os.getcwd()
    os.chdir(REPO)  # the written files name their sources relative to the repository
    try:
        _build(names, rdir, adir, out)
        if names is None and robots_dir is None:
            (REPO / "robots" / "imported" / "README.md").write_text(index_text())
    finally:
        os.chdir(here)
    return out


def _build(names: list[str] | None, rdir: Path, adir: Path, out: list[Path]) -> None:
    from cablesim.robots.importer import ImportedRobot, write_imported

    for entry in CATALOGUE:
        if names is not None and entry.name not in names:
            continue
        imported = import_entry(entry)
        assert isinstance(imported, ImportedRobot)
        display = ", ".join(
            f"`robots/sources/{p.relative_to(sources_dir()).as_posix()}`" for p in imported.sources
        )
        built = write_imported(
            imported,
            adir / entry.name,
            description_file=rdir / f"{entry.name}.toml",
            source_display=display,
        )
        out.append(REPO / built.robot_file)


#: robots both tools describe: (CASPR entry, WireX source)
BOTH_TOOLS: tuple[tuple[str, str, str], ...] = (
    ("IPAnema 1", "caspr_ipanema_1", "wirex/IPAnema.wcrfx"),
    ("IPAnema 2", "caspr_ipanema_2", "wirex/IPAnema2.wcrfx"),
    ("CoGiRo", "caspr_cogiro", "wirex/CoGiRo.wcrfx"),
    ("SEGESTA", "caspr_segesta", "wirex/Segesta.wcrfx"),
    ("MACARM", "caspr_macarm", "wirex/MACARM.wcrfx"),
)
#: anchors and attachments closer than this [m] (after matching the cables) agree: both files
#: write millimetres or finer
AGREE_TOL = 1e-3


def compare_sources() -> list[dict[str, object]]:
    """For each robot that both CASPR and WireX describe: the two sources' data side by side.

    Cables are matched by the assignment that minimises Σ |ΔA_i| + |ΔB_i| (the tools number them
    differently); ``anchor_gap`` / ``attachment_gap`` are the largest differences [m] after it.
    """
    import numpy as np
    from scipy.optimize import linear_sum_assignment

    from cablesim.robots.importer import ImportedRobot
    from cablesim.robots.wirex import import_wirex

    by_name = {e.name: e for e in CATALOGUE}
    rows = []
    for label, caspr_name, wirex_source in BOTH_TOOLS:
        c = import_entry(by_name[caspr_name])
        w = import_wirex(sources_dir() / wirex_source)
        assert isinstance(c, ImportedRobot)
        row: dict[str, object] = {"robot": label, "caspr": caspr_name, "wirex": wirex_source}
        cm, wm = c.mapping, w.mapping
        ca = np.array([x["anchor"] for x in cm["cable"]], dtype=float)
        cb = np.array([x["attachment"] for x in cm["cable"]], dtype=float)
        wa = np.array([x["anchor"] for x in wm["cable"]], dtype=float)
        wb = np.array([x["attachment"] for x in wm["cable"]], dtype=float)
        row["cables"] = (len(ca), len(wa))
        if len(ca) == len(wa):
            shift = wa.mean(axis=0) - ca.mean(axis=0)
            for key, offset in (("", np.zeros(3)), ("_shifted", shift)):
                cost = np.linalg.norm(ca[:, None] + offset - wa[None], axis=2) + np.linalg.norm(
                    cb[:, None] - wb[None], axis=2
                )
                i, j = linear_sum_assignment(cost)
                row["anchor_gap" + key] = float(
                    np.linalg.norm(ca[i] + offset - wa[j], axis=1).max()
                )
                row["attachment_gap" + key] = float(np.linalg.norm(cb[i] - wb[j], axis=1).max())
            row["shift"] = [round(float(v), 6) for v in shift]
        row["mass"] = (cm["platform"]["mass"], wm["platform"]["mass"])
        row["inertia"] = (
            [cm["platform"]["inertia"][k][k] for k in range(3)],
            [wm["platform"]["inertia"][k][k] for k in range(3)],
        )
        row["t_max"] = (max(x["t_max"] for x in cm["cable"]), wm["cables"]["t_max"])
        radii = {x["pulley"]["radius"] for x in wm["cable"] if "pulley" in x}
        row["pulleys"] = ("none", f"r_p = {', '.join(str(r) for r in sorted(radii))} m")
        rows.append(row)
    return rows


def comparison_table() -> str:
    """:func:`compare_sources` as a Markdown table."""

    def pair(v: object) -> str:
        assert isinstance(v, tuple)
        return f"{v[0]} / {v[1]}"

    lines = [
        "| robot | cables (CASPR / WireX) | largest anchor gap [m] | after shifting the frame "
        "[m] | largest attachment gap [m] | mass [kg] | inertia diagonal [kg·m²] | t_max [N] | "
        "pulleys | verdict |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in compare_sources():
        if "anchor_gap" not in r:
            gap = shifted = attach = "—"
            verdict = "differ: another cable count"
        else:
            gaps: dict[str, float] = {
                k: float(r[k])  # type: ignore[arg-type]
                for k in ("anchor_gap", "anchor_gap_shifted", "attachment_gap")
            }
            a, a_s, b = gaps["anchor_gap"], gaps["anchor_gap_shifted"], gaps["attachment_gap"]
            b_s = float(r["attachment_gap_shifted"])  # type: ignore[arg-type]
            gap, attach = f"{a:.4g}", f"{b:.4g}"
            shifted = f"{a_s:.4g} (by {r['shift']})"
            if a <= AGREE_TOL:
                verdict = "anchors agree"
            elif a_s <= AGREE_TOL:
                verdict = f"anchors agree in frames shifted by {r['shift']} m"
            else:
                verdict = "anchors differ"
            verdict += (
                ", attachments agree" if max(b, b_s) <= AGREE_TOL else (", attachments differ")
            )
            mass = r["mass"]
            same = mass[0] == mass[1]  # type: ignore[index]
            verdict += ", platform agrees" if same else ", platform data differ"
        lines.append(
            f"| {r['robot']} | {pair(r['cables'])} | {gap} | {shifted} | {attach} | "
            f"{pair(r['mass'])} | {pair(r['inertia'])} | {pair(r['t_max'])} | "
            f"{pair(r['pulleys'])} | {verdict} |"
        )
    return "\n".join(lines) + "\n"


def index_text() -> str:
    """``robots/imported/README.md``: the shipped imported robots, what was not shipped and why,
    the comparison of the robots both tools describe, and the sources' attribution."""
    from cablesim.robots.caspr import CASPR_LICENCE
    from cablesim.robots.spec import load_description
    from cablesim.robots.wirex import WIREX_LICENCE

    lines = [
        "# Robots imported from CASPR and WireX",
        "",
        "Robot description files written by `cablesim robot import` from the two tools' "
        "published model files (kept, with their licences, under `robots/sources/`), built into "
        "`assets/imported/<name>/` where `cablesim robots` lists them and `Robot.load(name)` "
        "loads them. Rebuild them all with `python -m cablesim.robots.catalogue` "
        "(`cablesim/robots/catalogue.py` names each source and option). Each built README "
        "names its source, the source's licence, what the importer chose and what it did not "
        "import.",
        "",
        f"- CASPR: {CASPR_LICENCE}.",
        f"- WireX: {WIREX_LICENCE}.",
        "",
        "| robot | cables | motion | drive | home position [m] | source |",
        "|---|---|---|---|---|---|",
    ]
    for entry in CATALOGUE:
        desc = load_description(REPO / "robots" / "imported" / f"{entry.name}.toml")
        lines.append(
            f"| `{entry.name}` | {desc.n_cables} | {desc.motion} | {desc.drive_kind} | "
            f"{list(desc.home.position)} | {source_of(entry.name)} |"
        )
    lines += ["", "## Not shipped", "", "| source | why |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in NOT_SHIPPED.items()]
    lines += [
        "",
        "## Robots both tools describe",
        "",
        "Cables are matched between the two files by the assignment that minimises "
        'Σ |ΔA_i| + |ΔB_i| (the tools number them differently); "after shifting the frame" '
        "moves CASPR's anchors by the difference of the two anchor centroids first. Geometry "
        f"agrees within {AGREE_TOL} m. WireX's platform data are, in all five files, WireLib's "
        "writer defaults (25 kg, Ixx = 14 kg·m², WireLib's reader ignores them); CASPR's "
        "IPAnema 1 repeats the same numbers.",
        "",
        comparison_table().rstrip(),
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover - maintenance entry point
    import sys

    for path in build_catalogue(sys.argv[1:] or None):
        print(path)
