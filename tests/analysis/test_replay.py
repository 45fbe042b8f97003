"""The Meshcat replays, checked in what the saved page replays: its scene tree, transforms,
animation keyframes and camera, decoded from the page's Meshcat commands (msgpack, brought by
the test extra's dask[distributed]), and in headless Chromium (see conftest.py)."""

import base64
import copy
import re
from pathlib import Path

import msgpack
import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.tree import UnitInertia

from dqdrake.analysis.replay import (
    MAX_FRAMES,
    equivalent_box,
    frame_camera,
    local_meshcat,
    make_replay,
    replay_frames,
)
from dqdrake.scenario import load_scenario, simulate

ROOT = Path(__file__).parents[2]
MESHCAT_CAMERA = {"position": [3.0, 1.0, 0.0], "fov": 75.0, "near": 0.01, "far": 100.0}


def z_up(three) -> np.ndarray:
    """A point of three.js' y-up world (Meshcat's camera commands) in Meshcat's z-up world."""
    x, y, z = three
    return np.array([x, -z, y])


class Page:
    """The Meshcat commands of a StaticHtml page, by kind."""

    def __init__(self, page: str):
        blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", page)
        commands = [msgpack.unpackb(base64.b64decode(b), strict_map_key=False) for b in blobs]
        self.objects = {c["path"]: c["object"] for c in commands if c["type"] == "set_object"}
        self.transforms = {
            c["path"]: np.array(c["matrix"]).reshape(4, 4).T
            for c in commands
            if c["type"] == "set_transform"
        }
        animations = [c for c in commands if c["type"] == "set_animation"]
        self.tracks = {
            a["path"]: {track["name"]: track["keys"] for track in a["clip"]["tracks"]}
            for c in animations
            for a in c["animations"]
        }
        camera = {**MESHCAT_CAMERA, "target": [0.0, 0.0, 0.0]}  # Meshcat's defaults
        for c in commands:
            if c["type"] == "set_target":
                camera["target"] = c["value"]
            elif c["type"] == "set_property" and c["path"] == "/Cameras/default/rotated/<object>":
                camera[c["property"]] = c["value"]
            elif c["type"] == "set_object" and c["path"] == "/Cameras/default/rotated":
                camera.update(c["object"]["object"])
        self.camera = camera

    def keyframe_times(self, path: str) -> list[int]:
        return [key["time"] for key in self.tracks[path][".position"]]

    def pose(self, path: str, frame: int) -> np.ndarray:
        """X (4 x 4) of ``path`` in its parent at keyframe ``frame``."""
        p = self.tracks[path][".position"][frame]["value"]
        x, y, z, w = self.tracks[path][".quaternion"][frame]["value"]  # three.js order
        return RigidTransform(DrakeQuaternion(w, x, y, z), p).GetAsMatrix4()

    def assert_in_view(self, points: np.ndarray) -> None:
        """Every point (z-up world) inside the camera's vertical field of view, between its
        near and far planes."""
        c = self.camera
        position, target = z_up(c["position"]), z_up(c["target"])
        axis = (target - position) / np.linalg.norm(target - position)
        d = np.asarray(points) - position
        distance = np.linalg.norm(d, axis=1)
        angle = np.degrees(np.arccos(np.clip(d @ axis / distance, -1.0, 1.0)))
        assert angle.max() < c["fov"] / 2, (angle.max(), c)
        assert c["near"] < distance.min() and distance.max() < c["far"], (distance, c)


def point(X: np.ndarray) -> np.ndarray:
    return X[:3, 3]


def test_equivalent_box_has_the_bodys_inertia():
    mass, moments = 2.0, np.array([1.0, 0.63, 0.85])
    R = RotationMatrix.MakeZRotation(0.4) @ RotationMatrix.MakeXRotation(-1.1)
    inertia = R.matrix() @ np.diag(moments) @ R.matrix().T
    edges, R_B_box = equivalent_box(mass, inertia)
    box = mass * UnitInertia.SolidBox(*edges).CopyToFullMatrix3()
    np.testing.assert_allclose(R_B_box @ box @ R_B_box.T, inertia, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R_B_box), 1.0, atol=1e-12)


@pytest.fixture(scope="module")
def rigid_body():
    scenario = load_scenario(ROOT / "scenarios" / "rigid_body_sinusoidal_tracking.yaml")
    return scenario, simulate(scenario, duration=2.0)


@pytest.fixture(scope="module")
def molniya():
    scenario = load_scenario(ROOT / "scenarios" / "orbit_molniya_ellipse_tracking.yaml")
    return scenario, simulate(scenario, duration=60.0)


def test_replay_draws_the_chaser_box_and_animates_both_frames_from_the_logs(rigid_body):
    scenario, result = rigid_body
    page = Page(make_replay(result, scenario).StaticHtml())
    for path in ("/chaser/body", *(f"/{f}/{a}" for f in ("chaser/axes", "desired") for a in "xyz")):
        assert path in page.objects, path
    box = page.objects["/chaser/body"]["geometries"][0]
    edges, _ = equivalent_box(scenario.body.mass, scenario.body.inertia)
    np.testing.assert_allclose([box["width"], box["height"], box["depth"]], edges, rtol=1e-12)
    _, frames = replay_frames(result, frames_per_second=10.0)
    for k, name in enumerate(("/chaser", "/desired")):
        assert page.keyframe_times(name) == list(range(len(frames))) == list(range(21))
        for frame in (0, len(frames) - 1):
            np.testing.assert_allclose(
                page.pose(name, frame), frames[frame][k].GetAsMatrix4(), atol=1e-12
            )
    # The chaser moves (5.2 m in I over the 2 s, measured).
    assert np.linalg.norm(point(page.pose("/chaser", 20)) - point(page.pose("/chaser", 0))) > 1.0


def test_replay_camera_frames_the_chaser_and_desired_paths(rigid_body, molniya):
    for scenario, result in (rigid_body, molniya):
        page = Page(make_replay(result, scenario).StaticHtml())
        _, frames = replay_frames(result, frames_per_second=10.0)
        origins = np.array([X.translation() for poses in frames for X in poses])
        page.assert_in_view(origins)
        # Aimed at the middle of the scene, not at an origin the paths may be far from.
        middle = 0.5 * (origins.min(axis=0) + origins.max(axis=0))
        np.testing.assert_allclose(z_up(page.camera["target"]), middle, atol=1e-9)


@pytest.mark.parametrize("size", [0.001, 1.0, 1000.0])
def test_frame_camera_sees_a_scene_of_any_size(size):
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 2) for z in (0, 0.5)])
    points = size * corners + np.array([40.0, -7.0, 3.0]) * size
    meshcat = local_meshcat()
    frame_camera(meshcat, points)
    # Meshcat's own planes (0.01 m, 100 m) would cut off the smallest and the largest.
    Page(meshcat.StaticHtml()).assert_in_view(points)


def test_orbital_replay_is_drawn_in_the_target_frame_with_bounded_frames(molniya):
    _, result = molniya
    fps, frames = replay_frames(result, frames_per_second=1000.0)
    # 60 s at 1000 fps would be 60,000 frames: capped at MAX_FRAMES.
    assert len(frames) <= MAX_FRAMES + 1 and fps == MAX_FRAMES / 60.0
    # In T, D rides the 10 m x 20 m ellipse and the chaser starts 8.7 m from D (not 4e7 m).
    for X_chaser, X_desired in frames:
        assert 9.0 < np.linalg.norm(X_desired.translation()) < 21.0
        assert np.linalg.norm(X_chaser.translation()) < 40.0


def test_rigid_body_replay_is_in_the_inertial_frame(rigid_body):
    scenario, result = rigid_body
    _, frames = replay_frames(result, frames_per_second=10.0)
    # D starts at I's origin with q_DI = 1, so the chaser sits at r^I = R(q_BD) r^B_B/D.
    from dqdrake.algebra import DualQuaternion

    s0 = scenario.initial_state
    r_I = DualQuaternion.from_pose(s0.q_BD, r_B=s0.r_BD_B).translation_in_parent()
    np.testing.assert_allclose(frames[0][0].translation(), r_I, atol=1e-12)
    np.testing.assert_allclose(frames[0][1].translation(), 0.0, atol=1e-15)


BODY = "/testbed/platform"
PLATFORM_GEOMETRY = (
    "upper_stage/bus",
    "upper_stage/air_bearing",
    "lower_stage/base",
    "lower_stage/column",
    *(f"upper_stage/nozzle_{k}" for k in range(1, 13)),
    *(f"gimbal_{i}/gimbal_{i}_frame" for i in range(1, 5)),
    *(f"wheel_{i}/wheel_{i}_disk" for i in range(1, 5)),
)


@pytest.fixture(scope="module")
def platform_page(tmp_path_factory):
    """The replay of the first second of §6.7.4 (whose clock starts at 17.5 s), written."""
    from dqdrake.platform.scenario.outputs import write_platform_replay

    scenario = load_scenario(ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml")
    assert scenario.start_time == 17.5
    result = simulate(copy.deepcopy(scenario), duration=1.0)
    return write_platform_replay(result, scenario, tmp_path_factory.mktemp("5dof") / "replay.html")


def geometry_in_meshcat(page: Page, geometry: str, frame: int = 0) -> np.ndarray:
    """Where ``geometry`` (body/name) is drawn at ``frame``, in Meshcat's z-up world."""
    body = geometry.split("/")[0]
    X = page.transforms["/testbed"] @ page.pose(f"{BODY}/{body}", frame)
    return point(X @ page.transforms[f"{BODY}/{geometry}"])


def test_platform_replay_is_upright_centred_framed_and_moves_from_its_first_frame(platform_page):
    page = Page(platform_page.read_text())
    assert {f"{BODY}/{g}" for g in PLATFORM_GEOMETRY} <= set(page.objects)
    assert {"/testbed/path", "/testbed/reference_path"} <= set(page.objects)
    # Upright: the bus is drawn 1.35 m above the centre of the base, which stands on the grid.
    bus, base = (geometry_in_meshcat(page, g) for g in ("upper_stage/bus", "lower_stage/base"))
    assert bus[2] - base[2] > 1.0 and 0.0 < base[2] < 0.1, (bus, base)
    # Centred: CR (3.0, 2.2) m from O_I is drawn at Meshcat's origin (the path spans 1 mm).
    cr = [point(page.transforms["/testbed"] @ page.pose(f"{BODY}/upper_stage", k)) for k in (0, 10)]
    assert np.abs(np.array(cr)[:, :2]).max() < 0.01, cr
    # Animated from frame 0 (not from 17.5 s x 10 fps = frame 175), one keyframe per frame,
    # and the bus turns from the first frame to the next.
    for body in ("upper_stage", "lower_stage", "gimbal_1", "wheel_1"):
        assert page.keyframe_times(f"{BODY}/{body}") == list(range(11)), body
    turn = page.pose(f"{BODY}/upper_stage", 1)[:3, :3] - page.pose(f"{BODY}/upper_stage", 0)[:3, :3]
    assert np.abs(turn).max() > 1e-5
    # Framed: aimed at the platform, and the bus, the base and CR's path are in view.
    target = z_up(page.camera["target"])
    assert np.linalg.norm(target[:2] - cr[0][:2]) < 0.1 and 0.0 < target[2] < bus[2], target
    page.assert_in_view(np.array([bus, base, *cr]))


PLATFORM_PROBE = """
viewer.scene.updateMatrixWorld(true);
const V = viewer.camera.position.constructor;
const at = (path) => {
  const node = viewer.scene_tree.find(path.split("/").filter((s) => s.length > 0));
  const p = new V().setFromMatrixPosition(node.object.matrixWorld);
  return {world: p.toArray(), screen: p.clone().project(viewer.camera).toArray()};
};
let meshes = 0;
viewer.scene.traverse((o) => { if (o.isMesh) meshes += 1; });
return {bus: at("BODY/upper_stage/bus"), base: at("BODY/lower_stage/base"), meshes: meshes,
        time: viewer.animator.mixer.time};
""".replace("BODY", BODY)


def test_platform_replay_in_chromium_shows_the_bus_above_the_base_on_screen(
    platform_page, browser_probe
):
    seen = browser_probe(platform_page, PLATFORM_PROBE)
    assert "error" not in seen, seen
    # three.js' world is y-up: the bus is drawn 1.35 m above the base, both on screen
    # (normalised device coordinates within [-1, 1], depth between the near and far planes).
    assert seen["bus"]["world"][1] - seen["base"]["world"][1] > 1.0, seen
    for part in ("bus", "base"):
        assert np.abs(seen[part]["screen"]).max() < 1.0, seen
    assert seen["meshes"] >= len(PLATFORM_GEOMETRY), seen
    assert seen["time"] > 0.0, seen  # the animation plays on load


ORBIT_PROBE = """
viewer.scene.updateMatrixWorld(true);
const V = viewer.camera.position.constructor;
const screen = (path) => {
  const node = viewer.scene_tree.find(path.split("/").filter((s) => s.length > 0));
  return new V().setFromMatrixPosition(node.object.matrixWorld).project(viewer.camera).toArray();
};
return {chaser: screen("/chaser/body"), desired: screen("/desired"),
        time: viewer.animator.mixer.time};
"""


def test_rigid_body_replay_in_chromium_shows_the_chaser_and_desired_frame(
    rigid_body, tmp_path, browser_probe
):
    from dqdrake.analysis.replay import write_replay

    scenario, result = rigid_body
    seen = browser_probe(write_replay(result, scenario, tmp_path / "replay.html"), ORBIT_PROBE)
    assert "error" not in seen, seen
    for part in ("chaser", "desired"):
        assert np.abs(seen[part]).max() < 1.0, seen
    assert seen["time"] > 0.0, seen  # the animation plays on load
