"""The Meshcat replay: the chaser drawn as its inertia-equivalent box, animated from the logs."""

from pathlib import Path

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.multibody.tree import UnitInertia

from dqdrake.analysis.replay import equivalent_box, make_replay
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
