"""The Meshcat replay: the chaser drawn as its inertia-equivalent box, animated from the logs."""

from pathlib import Path

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.multibody.tree import UnitInertia

from dqdrake.analysis.replay import MAX_FRAMES, equivalent_box, make_replay, replay_frames
from dqdrake.scenario import load_scenario, simulate

ROOT = Path(__file__).parents[2]


def test_equivalent_box_has_the_bodys_inertia():
    mass, moments = 2.0, np.array([1.0, 0.63, 0.85])
    R = RotationMatrix.MakeZRotation(0.4) @ RotationMatrix.MakeXRotation(-1.1)
    inertia = R.matrix() @ np.diag(moments) @ R.matrix().T
    edges, R_B_box = equivalent_box(mass, inertia)
    box = mass * UnitInertia.SolidBox(*edges).CopyToFullMatrix3()
    np.testing.assert_allclose(R_B_box @ box @ R_B_box.T, inertia, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R_B_box), 1.0, atol=1e-12)


def test_replay_scene_has_chaser_and_desired_frame():
    scenario = load_scenario(ROOT / "scenarios" / "rigid_body_sinusoidal_tracking.yaml")
    meshcat = make_replay(simulate(scenario, duration=1.0), scenario)
    for path in ("/chaser/body", "/chaser/axes/x", "/desired/z"):
        assert meshcat.HasPath(path)
    assert len(meshcat.StaticHtml()) > 100_000


def test_orbital_replay_is_drawn_in_the_target_frame_with_bounded_frames():
    scenario = load_scenario(ROOT / "scenarios" / "orbit_molniya_ellipse_tracking.yaml")
    result = simulate(scenario, duration=60.0)
    fps, frames = replay_frames(result, frames_per_second=1000.0)
    # 60 s at 1000 fps would be 60,000 frames: capped at MAX_FRAMES.
    assert len(frames) <= MAX_FRAMES + 1 and fps == MAX_FRAMES / 60.0
    # In T, D rides the 10 m x 20 m ellipse and the chaser starts 8.7 m from D (not 4e7 m).
    for X_chaser, X_desired in frames:
        assert 9.0 < np.linalg.norm(X_desired.translation()) < 21.0
        assert np.linalg.norm(X_chaser.translation()) < 40.0


def test_rigid_body_replay_is_in_the_inertial_frame():
    scenario = load_scenario(ROOT / "scenarios" / "rigid_body_sinusoidal_tracking.yaml")
    result = simulate(scenario, duration=2.0)
    _, frames = replay_frames(result, frames_per_second=10.0)
    # D starts at I's origin with q_DI = 1, so the chaser sits at r^I = R(q_BD) r^B_B/D.
    from dqdrake.algebra import DualQuaternion

    s0 = scenario.initial_state
    r_I = DualQuaternion.from_pose(s0.q_BD, r_B=s0.r_BD_B).translation_in_parent()
    np.testing.assert_allclose(frames[0][0].translation(), r_I, atol=1e-12)
    np.testing.assert_allclose(frames[0][1].translation(), 0.0, atol=1e-15)
