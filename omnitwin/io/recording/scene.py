"""The static scene of a recording (floor, wheels, drive directions, obstacles, planned paths) and its blueprint."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from omnitwin.io.recording.layout import Layout, yaw_quaternions_xyzw
from omnitwin.io.recording.paths import TIMELINE_TIME, Paths, normalise_prefix

if TYPE_CHECKING:
    from omnitwin.scenario.schema import Scenario

WHEEL_TYPE_COLOURS = np.array([[230, 80, 80], [80, 200, 80], [80, 120, 240]], dtype=np.uint8)
FLOOR_COLOUR = (110, 110, 110)
OBSTACLE_COLOUR = (90, 90, 90)
DRIVE_ARROW_M = 0.06  # drawn length of a wheel's drive direction


def log_scene(rec: rr.RecordingStream, paths: Paths, scenario: Scenario, layout: Layout) -> None:
    """Everything that does not move, logged once as static data."""
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log(paths.world, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    _log_floor(rec, paths, scenario, layout)
    _log_obstacles(rec, paths, scenario, layout.bottom_z_m)
    for i, name in enumerate(layout.names):
        line_xy = layout.polylines_xy[i]
        if line_xy is not None:
            line = np.column_stack([line_xy, np.full(len(line_xy), layout.bottom_z_m + 0.002)])
            rec.log(f"{paths.package(name)}/planned", rr.LineStrips3D([line], radii=0.01, colors=layout.colour(i)), static=True)


def _log_floor(rec: rr.RecordingStream, paths: Paths, scenario: Scenario, layout: Layout) -> None:
    z = layout.bottom_z_m
    hexes = scenario.floor.hexagon_corners_xy()
    closed = np.concatenate([hexes, hexes[:, :1]], axis=1)
    strips = np.concatenate([closed, np.full((*closed.shape[:2], 1), z)], axis=2)
    rec.log(paths.hexagons, rr.LineStrips3D(strips, radii=0.002, colors=FLOOR_COLOUR), static=True)
    wheels = np.column_stack([layout.wheel_xy, np.full(len(layout.wheel_xy), z)])
    colours = WHEEL_TYPE_COLOURS[layout.wheel_type]
    rec.log(paths.wheels, rr.Points3D(wheels, radii=0.008, colors=colours), static=True)
    drive = np.column_stack([scenario.floor.wheel_drive_xy * DRIVE_ARROW_M, np.zeros(len(wheels))])
    rec.log(paths.drive, rr.Arrows3D(vectors=drive, origins=wheels, radii=0.003, colors=colours), static=True)


def _log_obstacles(rec: rr.RecordingStream, paths: Paths, scenario: Scenario, z: float) -> None:
    for o in scenario.obstacles:
        x, y, yaw = o.start_xyyaw
        rec.log(
            paths.obstacle(o.name),
            rr.Boxes3D(
                centers=[[x, y, z + o.height_m / 2]],
                half_sizes=[[o.length_m / 2, o.width_m / 2, o.height_m / 2]],
                quaternions=[rr.Quaternion(xyzw=yaw_quaternions_xyzw(yaw))],
                colors=OBSTACLE_COLOUR,
                labels=o.name,
                fill_mode=rr.components.FillMode.Solid,
            ),
            static=True,
        )


def default_blueprint(scenario: Scenario, prefixes: Sequence[str] = ("",)) -> rrb.Blueprint:
    """3D floor view, run summary and log; one tab of time series per package (all prefixes overlaid)."""
    ps = [Paths(normalise_prefix(x)) for x in prefixes]

    def series(name: str, sub: str, title: str) -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(origin="/", contents=[f"{p.plots(name)}/{sub}/**" for p in ps], name=title)

    tabs: list[rrb.Container] = []
    for spec in scenario.packages:
        name = spec.body.name
        tabs.append(
            rrb.Grid(
                series(name, "error", f"{name} errors [m]"),
                series(name, "sigma", f"{name} sliding surfaces [m]"),
                series(name, "command", f"{name} u*, u_c [V]"),
                series(name, "fica", f"{name} FICA g_sg, theta_da"),
                series(name, "voltage", f"{name} wheel voltages [V]"),
                series(name, "current", f"{name} wheel currents [A]"),
                series(name, "diagnostics", f"{name} engine diagnostics"),
                grid_columns=2,
                name=name,
            )
        )
    if scenario.sensing.model == "camera":
        views = [rrb.Spatial2DView(origin=p.camera(c.name), name=f"camera {c.name}{p.series_suffix}") for p in ps for c in scenario.sensing.cameras]
        tabs.append(rrb.Grid(*views, name="camera"))
    tabs.append(
        rrb.Vertical(
            rrb.TimeSeriesView(
                origin="/", contents=[f"{p.run}/min_clearance" for p in ps] + [f"{p.run}/collision" for p in ps], name="min clearance [m], collision"
            ),
            rrb.TextDocumentView(origin="/", contents=[f"{p.run}/collisions" for p in ps], name="collisions"),
            name="run",
        )
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin="/", contents=[f"{p.world}/**" for p in ps], name="floor"),
                rrb.Horizontal(
                    rrb.TextDocumentView(origin="/", contents=[f"{p.run}/summary" for p in ps], name="metrics"),
                    rrb.TextLogView(origin="/", contents=[p.log for p in ps], name="log"),
                ),
                row_shares=[3, 1],
            ),
            rrb.Tabs(*tabs),
            column_shares=[1, 1],
        ),
        rrb.TimePanel(timeline=TIMELINE_TIME),
        collapse_panels=False,
    )
