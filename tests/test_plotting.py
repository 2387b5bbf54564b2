"""Paper-style figures from real (short) runs of the shipped scenarios.

Each robot's figure set is written from a log made by the runner and read back as an image; the
drawn geometry and lengths are checked against independent computations (MuJoCo's forward
kinematics against the logged end-effector, the winch angles against the logged rest lengths).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from cablesim.cli import main as cli_main
from cablesim.plotting import build_figures, figure_set, load_source, plot_log
from cablesim.plotting.scara import LINK_LENGTH, scara_poses
from cablesim.recording import STATE_TOPIC, Recorder, read_mcap
from cablesim.runner import run_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

# short runs: long enough for every figure to have a transient, short enough for CI
RUNS = {
    "circle": ("trevisani2006_circle.toml", 0.5),  # [s]
    "khosravi": ("khosravi2011_setpoint.toml", 1.5),  # [s]: 150 records at 100 Hz
    "kntu_closed": ("kntu_lspb_qp.toml", 0.25),  # [s], with the analytic plant logged
    "kntu_open": ("kntu_freefall.toml", 0.2),  # [s]
}

COMMON = {"tensions", "solver_status"}
EXPECTED = {
    "circle": {"fig12_xy_response", "fig13_torques_tensions", "fig11_path"} | COMMON,
    "khosravi": {"fig2_rest_lengths", "fig3_task_space", "fig4_phase_portrait"} | COMMON,
    "kntu_closed": {"fig8_closed_loop", "fig9_errors"} | COMMON,
    "kntu_open": {"fig6_open_loop_z"} | COMMON,
}
GENERIC = {"position", "error"} | COMMON

# a written figure is at least this large [px]: the smallest figure is 8 in x 3.4 in at 120 dpi
MIN_WIDTH, MIN_HEIGHT = 900, 380
# a figure with axes, text and lines has many distinct colours (antialiasing) and is not blank:
# an empty white canvas has 1 colour and zero spread
MIN_COLOURS = 50
MIN_PIXEL_STD = 0.02  # [0-1 intensity]
# forward kinematics of the logged joint angles against the logged end-effector [m]: the same
# double-precision transforms of the same numbers, summed in a different order
FK_TOL = 1e-9
# L2 = r q + L0 from the logged winch angles and the model.xml attachment against the plotted L2
# [m, relative to L0]: MuJoCo writes the attachment's numbers with 6 significant digits, so L0
# is known to half a unit in the 6th digit
MODEL_XML_REL = 5e-6


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("logs")
    paths = {}
    for key, (name, duration) in RUNS.items():
        result = run_scenario(SCENARIOS / name, out, quiet=True, duration=duration)
        assert result.status == "completed", result.message
        paths[key] = result.path
    return paths


def _relabelled(
    source: Path, out: Path, robot: str, statuses: dict[int, str] | None = None
) -> Path:
    """The records of ``source`` rewritten with another robot name in the metadata (and some
    solver statuses replaced): a log of a robot the plotter does not know."""
    log = read_mcap(source)
    metadata = {**log.metadata, "robot": robot}
    attachments = {
        name: (log.attachment_media_types.get(name, "application/octet-stream"), data)
        for name, data in log.attachments.items()
    }
    with Recorder(out, metadata=metadata, attachments=attachments, channels=[STATE_TOPIC]) as rec:
        for k in range(len(log)):
            fields = {name: v[k] for name, v in log.fields.items() if name != "t"}
            if statuses and k in statuses:
                fields["solver_status"] = statuses[k]
            fields["solver_status"] = str(fields["solver_status"])
            rec.record(STATE_TOPIC, float(log.t[k]), fields)
    return out


def _check_png(path: Path) -> None:
    assert path.is_file() and path.stat().st_size > 0, path
    image = matplotlib.image.imread(path)  # raises on a file that is not a PNG
    height, width = image.shape[:2]
    assert width >= MIN_WIDTH and height >= MIN_HEIGHT, (path.name, image.shape)
    rgb = image[..., :3].reshape(-1, 3)
    assert float(rgb.std()) > MIN_PIXEL_STD, path.name
    # 8-bit channels packed into one integer per pixel: np.unique on rows is ~50x slower
    packed = (np.round(rgb * 255).astype(np.uint32) * np.array([1 << 16, 1 << 8, 1])).sum(axis=1)
    assert len(np.unique(packed)) > MIN_COLOURS, path.name


def _names(paths: list[Path], stem: str) -> set[str]:
    assert all(p.name.startswith(stem + "_") and p.suffix == ".png" for p in paths), paths
    return {p.stem.removeprefix(stem + "_") for p in paths}


@pytest.mark.parametrize("key", list(RUNS))
def test_paper_figure_set_is_written(logs: dict[str, Path], key: str, tmp_path: Path) -> None:
    paths = plot_log(logs[key], tmp_path)
    assert _names(paths, logs[key].stem) == EXPECTED[key]
    for path in paths:
        _check_png(path)


def test_unknown_robot_gets_the_generic_set(logs: dict[str, Path], tmp_path: Path) -> None:
    log = _relabelled(logs["circle"], tmp_path / "winch_robot.mcap", "my_winch_cdpr")
    assert figure_set("my_winch_cdpr")[0] == "generic"
    paths = plot_log(log, tmp_path / "figs")
    assert _names(paths, "winch_robot") == GENERIC | {"torques"}
    for path in paths:
        _check_png(path)


def test_force_cables_skip_torque_figures(logs: dict[str, Path], tmp_path: Path) -> None:
    assert "motor_torque" not in read_mcap(logs["kntu_closed"]).fields  # force-driven cables
    log = _relabelled(logs["kntu_closed"], tmp_path / "force_robot.mcap", "my_force_cdpr")
    paths = plot_log(log, tmp_path / "figs")
    assert _names(paths, "force_robot") == GENERIC
    # the paper set of the same robot has no torque figure either
    names = {f.name for f in build_figures(load_source(logs["kntu_closed"]))}
    assert not any("torque" in n for n in names), names


@pytest.mark.parametrize("key", list(RUNS))
def test_every_axis_has_units_and_every_figure_names_its_paper(
    logs: dict[str, Path], key: str
) -> None:
    for named in build_figures(load_source(logs[key])):
        title = named.figure.get_suptitle()
        assert title, named.name
        if named.name.startswith("fig"):
            number = named.name.split("_")[0].removeprefix("fig")
            assert f"fig. {number}:" in title, (named.name, title)
        for ax in named.figure.axes:
            labels = [ax.get_xlabel(), ax.get_ylabel()]
            if hasattr(ax, "get_zlabel"):
                labels.append(ax.get_zlabel())
            for label in labels:
                assert "[" in label and label.endswith("]"), (named.name, label)


def test_scara_links_end_at_the_logged_end_effector(logs: dict[str, Path]) -> None:
    src = load_source(logs["circle"])
    angles = src.log["passive_joint_angle"]
    expected = src.log["position"][:, :2]
    poses = scara_poses(angles, src.model)
    assert np.max(np.abs(poses.end - expected)) < FK_TOL
    np.testing.assert_allclose(np.linalg.norm(poses.elbow - poses.base, axis=1), LINK_LENGTH)
    np.testing.assert_allclose(np.linalg.norm(poses.end - poses.elbow, axis=1), LINK_LENGTH)
    # the published dimensions (no model in the log) draw the same robot: the asset uses them
    paper = scara_poses(angles, None)
    assert np.max(np.abs(paper.end - expected)) < FK_TOL
    np.testing.assert_allclose(paper.anchors, poses.anchors, atol=FK_TOL)


def test_path_figure_draws_links_and_dashed_cables(logs: dict[str, Path]) -> None:
    src = load_source(logs["circle"])
    path = next(f for f in build_figures(src) if f.name == "fig11_path")
    ax = path.figure.axes[0]
    links = [line for line in ax.lines if line.get_marker() == "o" and len(line.get_xdata()) == 3]
    cables = [
        line for line in ax.lines if line.get_linestyle() == "--" and len(line.get_xdata()) == 2
    ]
    assert len(links) >= 5
    assert len(cables) == 2 * src.n_cables  # at the start and at the end
    ends = np.array([[line.get_xdata()[-1], line.get_ydata()[-1]] for line in links])
    positions = src.log["position"][:, :2]
    # every drawn link ends at an end-effector position of the log
    assert np.max(np.min(np.linalg.norm(ends[:, None] - positions[None], axis=2), axis=1)) < FK_TOL


def test_plotted_rest_lengths_are_r_q_plus_l0(logs: dict[str, Path]) -> None:
    src = load_source(logs["khosravi"])
    fig2 = next(f for f in build_figures(src) if f.name == "fig2_rest_lengths")
    r = src.custom_numeric("cablesim_winch_radius")
    l0 = src.custom_numeric("cablesim_reference_length")
    assert r is not None and l0 is not None
    l2 = r[0] * src.log["motor_angle"] + l0  # paper 000: L2 = r q + L0
    target = src.scenario["controller"]["target_rest_length"]
    for i, ax in enumerate(fig2.figure.axes):
        actual = next(line for line in ax.lines if "actual" in str(line.get_label()))
        assert np.max(np.abs(actual.get_ydata() - l2[:, i])) < MODEL_XML_REL * l0[i]
        desired = next(line for line in ax.lines if "desired" in str(line.get_label()))
        assert desired.get_ydata()[0] == target[i]


def test_analytic_plant_is_overlaid(logs: dict[str, Path]) -> None:
    src = load_source(logs["kntu_closed"])
    assert src.analytic is not None
    fig8 = next(f for f in build_figures(src) if f.name == "fig8_closed_loop")
    line = next(line for line in fig8.figure.axes[0].lines if line.get_label() == "x analytic")
    np.testing.assert_array_equal(line.get_ydata(), src.analytic["position"][:, 0])
    assert line.get_linestyle() != "-"


def test_flagged_solver_steps_are_marked(logs: dict[str, Path], tmp_path: Path) -> None:
    flagged = {10: "fallback:least_violation", 11: "infeasible", 40: "pseudo_inverse:clamped"}
    log = _relabelled(logs["kntu_closed"], tmp_path / "flagged.mcap", "kntu_cdrpm", flagged)
    figures = {f.name: f for f in build_figures(load_source(log))}
    n = len(read_mcap(log))
    assert (
        f"({len(flagged)} of {n} records flagged)" in figures["solver_status"].figure.get_suptitle()
    )
    marks = next(
        line
        for line in figures["tensions"].figure.axes[0].lines
        if "flagged" in str(line.get_label())
    )
    t = read_mcap(log).t
    np.testing.assert_array_equal(marks.get_xdata(), t[sorted(flagged)])


def test_cli_plot(
    logs: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli_main(["plot", str(logs["kntu_open"]), "-o", str(tmp_path)]) == 0
    written = capsys.readouterr().out.split()
    assert {Path(p).name for p in written} == {
        f"kntu_freefall_{n}.png" for n in EXPECTED["kntu_open"]
    }
    assert cli_main(["plot", str(tmp_path / "missing.mcap"), "-o", str(tmp_path)]) == 2


def test_unknown_format_is_refused(logs: dict[str, Path], tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="format"):
        plot_log(logs["kntu_open"], tmp_path, fmt="bmp")
