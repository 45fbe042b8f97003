"""Platform parameters: the seed's totals are kept, the derived bodies are physical, and bad
values are named."""

import numpy as np
import pytest

from dqdrake.config import ConfigError
from dqdrake.platform.parameters import PlatformParameters


def test_the_upper_stage_totals_are_the_seeds():
    p = PlatformParameters()
    m_f, r_f, _ = p.bus_mass_properties()
    m_c = p.wheel_mass + p.gimbal_mass
    assert m_f + 4 * m_c == pytest.approx(p.m_s)
    com = (m_f * r_f + m_c * p.vscmg_positions().sum(axis=0)) / p.m_s
    np.testing.assert_allclose(com, p.r_s_CR_S, atol=1e-18)
    # At gamma = 0 the VSCMG terms of Eq. (192) are diagonal in the box cluster.
    J0 = p.upper_stage_inertia(np.zeros(4))
    np.testing.assert_allclose(
        J0 - p.I_f_mci_CR_S, np.diag([0.0082 * 2 + 0.0121 * 2] * 2 + [0.01456 * 4])
    )


@pytest.mark.parametrize("elevation", [0.0, 35.26, -20.0])
def test_vscmg_axes_are_right_handed_frames_with_the_gimbal_axes_at_the_elevation(elevation):
    A_g, A_s, A_t = PlatformParameters(vscmg_elevation_deg=elevation).vscmg_axes()
    for i in range(4):
        R = np.column_stack((A_g[:, i], A_s[:, i], A_t[:, i]))
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-15)
        assert np.linalg.det(R) == pytest.approx(1.0)
        # Above the I_S-J_S plane means toward -K_S (K_S points down).
        assert np.degrees(np.arcsin(-A_g[2, i])) == pytest.approx(elevation)
    # K_Gi0 is horizontal and tangential (normal to the unit's side).
    np.testing.assert_allclose(A_t[2], 0.0, atol=1e-15)
    sides = PlatformParameters().unit_directions().T
    np.testing.assert_allclose(np.sum(A_t * sides, axis=0), 0.0, atol=1e-15)
    # Zero elevation is the box: radial gimbal axes, spin axes along K_S.
    if elevation == 0.0:
        np.testing.assert_allclose(A_s, np.tile([[0.0], [0.0], [1.0]], (1, 4)), atol=1e-15)


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("m_s", 500.0, "no mass for the lower stage"),
        ("wheel_mass", 40.0, "outweigh the upper stage"),
        ("I_cs", np.full(4, 0.5), "gimbal 1 inertia"),
        ("T_max", np.ones(11), "T_max must be finite numbers of shape"),
        ("lower_stage_inertia_com", np.array([1.0, 1.0, 10.0]), "triangle inequality"),
        ("vscmg_elevation_deg", 90.0, "vscmg_elevation_deg must be within"),
    ],
)
def test_bad_parameters_are_named(field, value, message):
    p = PlatformParameters()
    setattr(p, field, value)
    with pytest.raises(ConfigError, match=rf"^platform[.:].*{message}"):
        p.check()


def test_parameters_load_from_scenario_yaml_with_overrides():
    from pydrake.common.yaml import yaml_load_typed

    from dqdrake.platform.multibody import make_platform_plant

    text = "m_s: 130.0\nvscmg_radius: 0.25\nT_max: [3, 1, 3, 5, 1, 4.5, 2, 1, 3, 3, 1, 5]\n"
    p = yaml_load_typed(schema=PlatformParameters, data=text)
    p.check()
    assert p.m_s == 130.0 and p.vscmg_radius == 0.25 and p.T_max[3] == 5.0
    assert p.m_t == 410.0  # the rest keep the seed's defaults
    model = make_platform_plant(p, "5dof", time_step=0.0)
    plant = model.plant
    bodies = [model.lower_stage, model.upper_stage, *model.gimbals, *model.wheels]
    total = sum(body.default_mass() for body in bodies)
    assert plant.num_bodies() == 1 + len(bodies)
    assert total == pytest.approx(410.0)
