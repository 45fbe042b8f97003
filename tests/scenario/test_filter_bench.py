"""The filter test bench (§4.6): loading and validation, and the seed's comparisons on
simulated Case 1 and Case 2 data."""

import copy

import numpy as np
import pytest
from config_checks import assert_check_names_the_field
from consistency_bar import consistency, passes

from dqdrake.analysis.estimation_metrics import POSE_COVARIANCE_ENTRIES, update_rows
from dqdrake.config import ConfigError
from dqdrake.filter_bench.scenario import FilterBench, validate_bench
from dqdrake.filter_bench.scenario.schema import (
    Convergence,
    FilterConfig,
    InitialEstimate,
    RigidBodyImuConfig,
)
from dqdrake.scenario import build_diagram, load_scenario, parse_scenario, simulate

CASE_1 = {
    rate: load_scenario(f"scenarios/filter_bench_case1_{rate}.yaml") for rate in ("10hz", "0p5hz")
}
QUANTITIES = (
    "rms_attitude_error_deg",
    "rms_position_error_mm",
    "rms_angular_velocity_error_deg_s",
    "rms_linear_velocity_error_mm_s",
)


@pytest.fixture(scope="module")
def case_1_runs():
    return {rate: simulate(copy.deepcopy(bench)) for rate, bench in CASE_1.items()}


@pytest.fixture(scope="module")
def case_1(case_1_runs):
    return {rate: result.metrics for rate, result in case_1_runs.items()}


def normalised_errors(bench, result, name):
    """One filter's pose errors over their sigma from P (N, 6) and innovations over their
    sigma from S (updates, m) at or after ``settle_time``: what the bench's consistency
    fractions count (§4.6, Figs 21-22)."""
    kind = next(f.kind for f in bench.filters if f.name == name)
    keep = result.times >= bench.settle_time
    x = result.logs[f"{name}_pose_error_state"][keep]
    variances = result.logs[f"{name}_covariance_diagonal"][keep][:, POSE_COVARIANCE_ENTRIES[kind]]
    nu, S = result.logs[f"{name}_innovation"], result.logs[f"{name}_innovation_covariance"]
    rows = update_rows(nu)
    rows = rows[result.times[rows] >= bench.settle_time]
    S_ii = S[rows][:, :: nu.shape[1] + 1]
    return x / np.sqrt(variances), nu[rows] / np.sqrt(S_ii)


def table(metrics, quantity):
    return np.array([metrics[f"{f}_{quantity}"] for f in ("dq_mekf", "qv_aekf", "sqv_aekf")])


def test_bench_files_load_as_filter_benches():
    bench = load_scenario("scenarios/filter_bench_case2_imu.yaml")
    assert isinstance(bench, FilterBench)
    assert [f.kind for f in CASE_1["10hz"].filters] == ["dq_mekf", "qv_aekf", "sqv_aekf"]
    diagram = build_diagram(bench)
    assert {s.get_name() for s in diagram.GetSystems()} >= {"truth", "pose_sensor", "imu"}


@pytest.mark.parametrize(
    "edit, message",
    [
        ("kind: bench", "kind must be one of balancing, filter_bench"),
        ("filters: [{name: a, kind: ukf}]", "filters\\[0\\].kind must be one of"),
        ("filters: [{name: a, kind: dq_mekf, P_tilde_0: [1, 2], Q: [0], R: [0]}]", "P_tilde_0"),
        ("filters: [{name: a, kind: qv_aekf, P_tilde_0: [1]}]", "takes P_0, not P_tilde_0"),
        ("filters: [{name: a, kind: qv_aekf, measurement: pose}]", "measurement must be"),
        ("filters: [{name: a, kind: dq_mekf_imu, measurement: pose}]", "P_tilde_0"),
        ("filters: [{name: a, kind: dq_mekf, wrong: 1}]", "unknown key 'filters\\[0\\].wrong'"),
        ("pose_sensor: {rate_hz: -1}", "pose_sensor.rate_hz must be positive"),
    ],
)
def test_bad_bench_fields_are_named(edit, message):
    text = open("scenarios/filter_bench_case1_10hz.yaml").read()
    key = edit.split(":")[0]
    lines, skipping = [], False
    for line in text.splitlines():
        if line.startswith(f"{key}:"):
            skipping = True
            lines.append(edit)
            continue
        if skipping and (line.startswith(" ") or line.startswith("#") or not line):
            continue
        skipping = False
        lines.append(line)
    with pytest.raises(ConfigError, match=message):
        parse_scenario("\n".join(lines))


UKF = {"name": "a", "kind": "dq_ukf", "P_tilde_0": np.ones(16), "Q": np.ones(12), "R": np.ones(7)}


@pytest.mark.parametrize(
    ("config", "section", "message"),
    [
        (RigidBodyImuConfig(rate_hz=0.0), "imu", r"rate_hz must be positive"),
        (RigidBodyImuConfig(accel_sigma=-1.0), "imu", r"accel_sigma must be non-negative"),
        (RigidBodyImuConfig(r_AB_B=[0.1, 0.0]), "imu", r"r_AB_B must be a list of 3"),
        (InitialEstimate(q_BI=[1.0, 0.0, 0.0, 0.1]), "initial_estimate", r"q_BI must be a unit"),
        (InitialEstimate(b_n=np.zeros(2)), "initial_estimate", r"b_n must be a list of 3"),
        (FilterConfig(**UKF | {"name": "a b"}), "filter", r"name must be a non-empty identifier"),
        (FilterConfig(**UKF | {"Q": -np.ones(12)}), "filter", r"Q must be non-negative"),
        (FilterConfig(**UKF, rate_hz=0.0), "filter", r"rate_hz must be positive"),
        (FilterConfig(**UKF, alpha=0.0), "filter", r"alpha must be positive"),
        (FilterConfig(**UKF, kappa=-12.0), "filter", r"kappa must be greater than -12"),
        (Convergence(attitude_deg=0.0), "convergence", r"attitude_deg must be positive"),
        (Convergence(position_mm=-1.0), "convergence", r"position_mm must be positive"),
    ],
)
def test_a_bad_bench_section_is_named_by_its_dotted_path(config, section, message):
    assert_check_names_the_field(config, section, message)


@pytest.mark.parametrize(
    ("file", "change", "message"),
    [
        ("case2_imu", lambda b: setattr(b.truth, "v_phase_deg", [0.0]), r"truth\.v_phase_deg"),
        ("case2_imu", lambda b: setattr(b.imu, "c", 0.0), r"imu\.c must be positive"),
        (
            "case2_imu",
            lambda b: setattr(b.initial_estimate, "b_v", [0.0]),
            r"initial_estimate\.b_v",
        ),
        (
            "case1_10hz_ukf",
            lambda b: setattr(b.convergence, "position_mm", 0.0),
            r"convergence\.position_mm must be positive",
        ),
    ],
)
def test_every_bench_section_is_checked_under_its_name(file, change, message):
    bench = copy.deepcopy(load_scenario(f"scenarios/filter_bench_{file}.yaml"))
    change(bench)
    with pytest.raises(ConfigError, match="^" + message):
        validate_bench(bench)


def test_imu_filter_needs_the_imu():
    bench = copy.deepcopy(load_scenario("scenarios/filter_bench_case2_imu.yaml"))
    bench.imu = None
    with pytest.raises(ConfigError, match=r"^filters\[0\]: a dq_mekf_imu needs the bench's imu"):
        validate_bench(bench)


def test_case_1_at_10_hz_is_consistent(case_1_runs):
    # Seed §4.6.1 (on real data the seed has 96.7% of each dq component and 98.8% of each
    # innovation component inside 3 sigma after 20 s): each component at least as often as the
    # binomial lower limit for its effective sample count (consistency_bar). Measured (seed
    # 1): NEES >= 99.5% (bars 96.7-99.0%: 10001 samples at 100 Hz, N_eff 27-444), NIS >= 99.8%
    # (bars 97.5-99.2%: 1000 updates, N_eff 47-1000), both filters; the bench's
    # *_3sigma_min_fraction metrics are the smallest fractions.
    bench, result = CASE_1["10hz"], case_1_runs["10hz"]
    for name in ("dq_mekf", "qv_aekf"):
        nees, nis = normalised_errors(bench, result, name)
        for quantity, z in (("nees", nees), ("nis", nis)):
            inside, bars, n_eff = consistency(z)
            assert np.all(inside >= bars), (name, quantity, inside, bars, n_eff)
            metric = result.metrics[f"{name}_{quantity}_3sigma_min_fraction"]
            assert metric == pytest.approx(inside.min(), abs=1e-12)


def test_case_1_overconfident_filter_fails_the_consistency_bar():
    # The DQ-MEKF beside a copy with Q, R and P_tilde_0 2.25x too small: the same gains and
    # estimates, every sigma 1.5x too small. Measured (60 s, 40 s after the settle time): NEES
    # 93.6-97.7% (5 of 6 components below their bars), NIS 95.25-99.25% (5 of 7 below their
    # bars of 95.9-98.95%; the former 95% bar let all seven pass).
    bench = copy.deepcopy(CASE_1["10hz"])
    overconfident = copy.deepcopy(bench.filters[0])
    overconfident.name = "overconfident"
    for field in ("Q", "R", "P_tilde_0"):
        setattr(overconfident, field, np.asarray(getattr(overconfident, field)) / 2.25)
    bench.filters = [bench.filters[0], overconfident]
    bench.simulation.duration = 60.0
    result = simulate(bench)
    np.testing.assert_allclose(
        result.logs["overconfident_pose_estimate"], result.logs["dq_mekf_pose_estimate"], atol=1e-9
    )
    for name, consistent in (("dq_mekf", True), ("overconfident", False)):
        for z in normalised_errors(bench, result, name):
            assert np.all(passes(z)) == consistent, (name, consistency(z))


def test_case_1_attitude_is_the_same_in_the_three_filters(case_1):
    # They represent and update the attitude identically (§4.6.1, Tables 6-7).
    for metrics in case_1.values():
        for quantity in ("rms_attitude_error_deg", "rms_angular_velocity_error_deg_s"):
            values = table(metrics, quantity)
            assert np.ptp(values) < 0.01 * values.mean(), (quantity, values)


def test_case_1_split_filter_is_worst_and_dq_mekf_gains_at_low_rate(case_1):
    # Table 6 (10 Hz): DQ-MEKF = QV-AEKF < SQV-AEKF. Table 7 (0.5 Hz): DQ-MEKF < QV-AEKF (seed
    # 68.8 vs 70.2 mm, 21.8 vs 22.2 mm/s) < SQV-AEKF. Measured over seeds 1-6 at 0.5 Hz: the
    # DQ-MEKF 1.7-2.0% lower in both; at 10 Hz within 0.05%.
    for rate, metrics in case_1.items():
        for quantity in ("rms_position_error_mm", "rms_linear_velocity_error_mm_s"):
            dq, qv, sqv = table(metrics, quantity)
            assert sqv > 1.5 * qv, (rate, quantity, dq, qv, sqv)
            if rate == "10hz":
                assert abs(dq - qv) < 0.005 * qv, (quantity, dq, qv)
            else:
                assert dq < 0.99 * qv, (quantity, dq, qv)


def test_case_2_gyro_and_accelerometer_filter_converges_and_estimates_the_biases():
    # Measured (seed 1): after 80 s 0.020 deg, 4.9 mm, 0.049 deg/s, 7.3 mm/s; final bias
    # errors 0.012 deg/s (from 0.33) and 0.56 mg (from 30). The seed's experiment: 0.20 deg,
    # 1.6 cm, 0.70 deg/s, 3.3 cm/s with real model errors.
    bench = load_scenario("scenarios/filter_bench_case2_imu.yaml")
    result = simulate(copy.deepcopy(bench))
    m = result.metrics
    assert result.status == "completed"
    assert m["dq_mekf_imu_rms_attitude_error_deg"] < 0.1
    assert m["dq_mekf_imu_rms_position_error_mm"] < 16.0
    assert m["dq_mekf_imu_rms_angular_velocity_error_deg_s"] < 0.7
    assert m["dq_mekf_imu_rms_linear_velocity_error_mm_s"] < 33.0
    assert m["dq_mekf_imu_final_gyro_bias_error_deg_s"] < 0.05
    assert m["dq_mekf_imu_final_accelerometer_bias_error_mg"] < 3.0
    # Consistent (the binomial bar of consistency_bar; measured >= 99.97% inside, NIS 100%),
    # and conservative: sigma of the pose error 3 to 4 times its RMS.
    for z in normalised_errors(bench, result, "dq_mekf_imu"):
        inside, bars, n_eff = consistency(z)
        assert np.all(inside >= bars), (inside, bars, n_eff)


def test_same_seed_same_numbers_other_seed_other_numbers():
    bench = copy.deepcopy(CASE_1["0p5hz"])
    a = simulate(bench, duration=10.0).logs["dq_mekf_pose_estimate"]
    b = simulate(copy.deepcopy(bench), duration=10.0).logs["dq_mekf_pose_estimate"]
    bench.seed = 2
    c = simulate(bench, duration=10.0).logs["dq_mekf_pose_estimate"]
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)
