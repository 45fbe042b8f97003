"""The Monte Carlo functional core without Drake: per-run draws, dispersions on dotted paths,
campaign files, the resumable run store, percentiles and the NEES chi-square band."""

import dataclasses as dc
import json

import numpy as np
import pytest
from scipy.stats import chi2

from dqdrake.montecarlo.campaign import CampaignError, parse_campaign
from dqdrake.montecarlo.dispersion import (
    Dispersion,
    DispersionError,
    Failure,
    apply_override,
    apply_values,
    draw_dispersions,
    run_seed,
    support_values,
)
from dqdrake.montecarlo.results import RunStore, write_csv
from dqdrake.montecarlo.stats import (
    average_nees,
    chi2_band,
    fraction_inside,
    nees,
    percentile_table,
)


@dc.dataclass
class Inner:
    euler_deg: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 2.0, 3.0]))
    factor: float = 1.1
    flags: np.ndarray = dc.field(default_factory=lambda: np.ones(4))
    count: int = 3
    q_SI: np.ndarray = dc.field(default_factory=lambda: np.array([0.5, 0.5, -0.5, 0.5]))


@dc.dataclass
class Toy:
    seed: int = 1
    inner: Inner = dc.field(default_factory=Inner)
    sigma_a: float = 0.1
    sigma_b: float = 0.2


def test_run_seed_is_a_deterministic_31_bit_function_of_base_seed_and_run():
    seeds = [run_seed(7, r) for r in range(200)]
    assert seeds == [run_seed(7, r) for r in range(200)]
    assert len(set(seeds)) == 200
    assert all(0 <= s < 2**31 for s in seeds)
    assert run_seed(8, 0) != run_seed(7, 0)


def test_draws_depend_on_base_seed_run_and_entry_only():
    entries = [
        Dispersion(("inner.euler_deg",), normal_sigma=[0.5, 0.5, 0.0]),
        Dispersion(("inner.factor",), uniform_half_width=0.02),
    ]
    a = draw_dispersions(Toy(), entries, 3, 11)
    assert a == draw_dispersions(Toy(), entries, 3, 11)  # the same run alone
    assert a != draw_dispersions(Toy(), entries, 3, 12)
    # an entry added at the end leaves the draws of the earlier ones unchanged
    more = [*entries, Dispersion(("sigma_a",), normal_sigma=0.01)]
    b = draw_dispersions(Toy(), more, 3, 11)
    assert {k: b[k] for k in a} == a
    assert a["inner.euler_deg"][2] == 3.0  # a zero sigma keeps the element
    assert abs(a["inner.factor"] - 1.1) <= 0.02


def test_normal_and_uniform_draws_have_their_stated_spread():
    # 4000 runs: the sample std of a N(0, 0.5^2) draw is within 5% (about 4.5 standard errors)
    entry = [
        Dispersion(("inner.factor",), normal_sigma=0.5),
        Dispersion(("sigma_a",), uniform_half_width=0.05),
    ]
    draws = [draw_dispersions(Toy(), entry, 0, r) for r in range(4000)]
    x = np.array([d["inner.factor"] for d in draws]) - 1.1
    u = np.array([d["sigma_a"] for d in draws]) - 0.1
    assert abs(x.std() / 0.5 - 1.0) < 0.05 and abs(x.mean()) < 0.03
    assert u.min() >= -0.05 and u.max() <= 0.05
    assert abs(u.std() / (0.05 / np.sqrt(3.0)) - 1.0) < 0.05


def test_multiply_applies_one_common_scale_to_every_path():
    entry = [Dispersion(("sigma_a", "sigma_b"), uniform_half_width=0.25, operation="multiply")]
    for r in range(20):
        d = draw_dispersions(Toy(), entry, 5, r)
        assert d["sigma_a"] / 0.1 == pytest.approx(d["sigma_b"] / 0.2, rel=1e-12)
        assert 0.75 <= d["sigma_a"] / 0.1 <= 1.25


def test_rotate_turns_a_quaternion_by_the_drawn_rotation_vector():
    """q (x) exp(dtheta/2): a unit quaternion whose rotation from the nominal has the drawn
    angle, with the stated spread per axis."""
    from dqdrake.algebra import quat_conj, quat_mul

    entry = [Dispersion(("inner.q_SI",), normal_sigma=0.01, operation="rotate")]
    q_0 = Inner().q_SI
    vectors = []
    for r in range(400):
        q = np.array(draw_dispersions(Toy(), entry, 3, r)["inner.q_SI"])
        assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15)
        dq = quat_mul(quat_conj(q_0), q)
        vectors.append(2.0 * dq[1:] * np.sign(dq[0]))
    spread = np.std(vectors, axis=0)
    assert np.all(np.abs(spread / 0.01 - 1.0) < 0.15)  # 400 draws: 3 sigma of the std is 11%
    with pytest.raises(DispersionError, match="rotate applies to a quaternion"):
        draw_dispersions(Toy(), [Dispersion(("inner.euler_deg",), normal_sigma=0.1,
                                            operation="rotate")], 3, 0)  # fmt: skip


def test_failure_sets_one_chosen_element_with_its_probability():
    entry = [Dispersion(("inner.flags",), failure=Failure(0.3, 0.0, (0, 1, 2)))]
    flags = np.array([draw_dispersions(Toy(), entry, 1, r)["inner.flags"] for r in range(2000)])
    failed = flags.sum(axis=1) < 4
    assert np.all(flags.sum(axis=1) >= 3) and np.all(flags[:, 3] == 1.0)
    # binomial(2000, 0.3): std 20.5 runs, so +-60 is about 3 sigma
    assert abs(failed.sum() - 600) < 60
    assert set(np.argmin(flags[failed], axis=1)) == {0, 1, 2}


def test_apply_keeps_field_types_and_the_nominal_is_untouched():
    toy = Toy()
    entries = [
        Dispersion(("inner.euler_deg",), normal_sigma=1.0),
        Dispersion(("inner.factor",), normal_sigma=0.1),
    ]
    values = draw_dispersions(toy, entries, 0, 0)
    assert toy.inner.factor == 1.1 and list(toy.inner.euler_deg) == [1.0, 2.0, 3.0]
    apply_values(toy, values)
    assert isinstance(toy.inner.euler_deg, np.ndarray) and toy.inner.euler_deg.shape == (3,)
    assert isinstance(toy.inner.factor, float) and toy.inner.factor == values["inner.factor"]
    apply_override(toy, "inner.count", 5)
    assert toy.inner.count == 5 and isinstance(toy.inner.count, int)


@pytest.mark.parametrize(
    "entry, message",
    [
        (Dispersion(("inner.nope",), normal_sigma=1.0), "has no field 'nope'; its fields: eul"),
        (Dispersion(("inner.factor.x",), normal_sigma=1.0), "is a value, not a mapping"),
        (Dispersion(("inner.euler_deg",), normal_sigma=[1.0, 2.0]), "2 sigma/half-width values"),
        (Dispersion(("inner.factor",), normal_sigma=[1.0, 2.0]), "a scalar field"),
        (Dispersion(("inner.factor",), failure=Failure(1.0, 0.0, (2,))), "not an element"),
        (Dispersion(("inner.flags",), failure=Failure(1.0)), "needs choices"),
    ],
)
def test_bad_dispersions_name_the_field(entry, message):
    with pytest.raises(DispersionError, match=message):
        draw_dispersions(Toy(), [entry], 0, 0)


def test_support_values_are_each_failure_choice_and_the_ends_of_each_range():
    """What a campaign validates before any run: each choice of a failure, every element at
    -w and +w of a uniform draw, at -3 and +3 sigma of a normal one (through the entry's
    operation)."""
    failure = Dispersion(("inner.flags",), failure=Failure(0.01, 0.0, (0, 3)))
    support = support_values(Toy(), failure)
    assert [label for label, _ in support] == ["failure.choices[0] = 0", "failure.choices[1] = 3"]
    assert [v["inner.flags"] for _, v in support] == [[0.0, 1.0, 1.0, 1.0], [1.0, 1.0, 1.0, 0.0]]
    uniform = Dispersion(("inner.euler_deg",), uniform_half_width=[0.5, 0.0, 2.0])
    ends = [v["inner.euler_deg"] for _, v in support_values(Toy(), uniform)]
    assert ends == [[0.5, 2.0, 1.0], [1.5, 2.0, 5.0]]
    normal = Dispersion(("sigma_a", "sigma_b"), normal_sigma=0.25, operation="multiply")
    ends = [(v["sigma_a"], v["sigma_b"]) for _, v in support_values(Toy(), normal)]
    assert ends == [
        pytest.approx((0.1 * 0.25, 0.2 * 0.25)),
        pytest.approx((0.1 * 1.75, 0.2 * 1.75)),
    ]
    # a choice outside the field is named with its place in the entry
    bad = Dispersion(("inner.flags",), failure=Failure(0.01, 0.0, (0, 7)))
    with pytest.raises(DispersionError, match=r"failure.choices\[1\] = 7: .*not an element"):
        support_values(Toy(), bad)


def test_dispersion_entry_checks():
    with pytest.raises(DispersionError, match="exactly one of"):
        Dispersion(("a",), normal_sigma=1.0, uniform_half_width=1.0)
    with pytest.raises(DispersionError, match="non-negative"):
        Dispersion(("a",), normal_sigma=-1.0)
    with pytest.raises(DispersionError, match="one of add, multiply, rotate"):
        Dispersion(("a",), normal_sigma=1.0, operation="scale")
    with pytest.raises(DispersionError, match="probability"):
        Dispersion(("a",), failure=Failure(1.5))


def test_campaign_file_errors_name_the_key(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("kind: platform\n")

    def parse(**raw):
        return parse_campaign({"scenario": "s.yaml", "runs": 3, **raw}, "c.yaml", tmp_path)

    assert parse().runs == 3
    for raw, message in [
        ({"runz": 3}, "unknown key"),
        ({"runs": 0}, "runs must be an integer from 1 to"),
        ({"runs": 10**7}, "runs must be an integer from 1 to 1,000,000"),
        ({"scenario": "missing.yaml"}, "scenario: no file at"),
        ({"duration": -1.0}, "duration must be a positive finite number"),
        ({"duration": float("inf")}, "duration must be a positive finite number"),
        ({"duration": float("nan")}, "duration must be a positive finite number"),
        ({"dispersions": [{"path": "a"}]}, r"dispersions\[0\]: .*exactly one of"),
        ({"dispersions": [{"path": "a", "sigma": 1}]}, r"dispersions\[0\]: unknown key"),
        ({"dispersions": [{"path": "a", "paths": ["b"], "normal_sigma": 1}]}, "not both"),
        ({"nees": {"settle": -1}}, "nees.settle"),
    ]:
        with pytest.raises(CampaignError, match=message):
            parse(**raw)
    # everything a result depends on is in the fingerprint, but not the number of runs
    assert parse().fingerprint() == parse(runs=10).fingerprint()
    assert parse().fingerprint() != parse(base_seed=1).fingerprint()
    assert parse().fingerprint() != parse(duration=2.0).fingerprint()


def _campaign(tmp_path, **raw):
    (tmp_path / "s.yaml").write_text("kind: platform\n")
    return parse_campaign({"scenario": "s.yaml", "runs": 4, **raw}, "c.yaml", tmp_path)


def _row(i, value=1.0):
    return {"run": i, "seed": run_seed(0, i), "status": "completed", "reason": None,
            "sim_time_s": 1.0, "wall_time_s": 0.1, "dispersion": {"a.b": [1.0, value]},
            "metrics": {"m_deg": value * i, "n_m": None}}  # fmt: skip


def test_store_resumes_drops_a_cut_line_and_refuses_another_campaign(tmp_path):
    campaign = _campaign(tmp_path)
    out = tmp_path / "out"
    store = RunStore(out, campaign)
    for i in (0, 2):
        store.append(_row(i))
    store.close()
    # an interruption in the middle of writing run 3's line
    with (out / "runs.jsonl").open("a") as f:
        f.write(json.dumps(_row(3))[:25])
    again = RunStore(out, campaign)
    assert sorted(again.rows) == [0, 2]
    assert (out / "runs.jsonl").read_text().count("\n") == 2  # the cut line is gone
    again.append(_row(3))
    again.append(_row(3))  # a run already recorded is not written twice
    again.close()
    lines = (out / "runs.jsonl").read_text().splitlines()
    assert [json.loads(x)["run"] for x in lines] == [0, 2, 3]
    with pytest.raises(CampaignError, match="different campaign"):
        RunStore(out, _campaign(tmp_path, base_seed=5))
    # a complete line that is not JSON is corruption, not an interruption
    (out / "runs.jsonl").write_text("{not json}\n" + lines[0] + "\n")
    with pytest.raises(CampaignError, match="line 1 is not a JSON"):
        RunStore(out, campaign)


def test_csv_and_percentiles(tmp_path):
    rows = [_row(i, value=float(i)) for i in range(21)]
    table = percentile_table(rows)
    x = np.array([i * float(i) for i in range(21)])
    assert table["m_deg"]["p5"] == pytest.approx(np.percentile(x, 5))
    assert table["m_deg"]["p50"] == 100.0 and table["m_deg"]["n"] == 21
    assert table["n_m"] == {"p5": None, "p50": None, "p95": None, "mean": None, "n": 0,
                            "n_null": 21}  # fmt: skip
    path = write_csv(rows, tmp_path / "runs.csv")
    header, first, *_ = path.read_text().splitlines()
    fixed = ["run", "seed", "status", "reason", "sim_time_s", "wall_time_s"]
    assert header.split(",") == [*fixed, "m_deg", "n_m", "dispersion.a.b[0]", "dispersion.a.b[1]"]
    assert first.split(",")[6:] == ["0.0", "", "1.0", "0.0"]


def test_nees_of_known_gaussian_errors():
    rng = np.random.default_rng(0)
    A = rng.standard_normal((6, 6))
    P = A @ A.T + 0.1 * np.eye(6)  # correlated
    e = rng.multivariate_normal(np.zeros(6), P, size=5000)
    values = nees(e, np.broadcast_to(P, (5000, 6, 6)))
    assert values[0] == pytest.approx(e[0] @ np.linalg.inv(P) @ e[0], rel=1e-9)
    # chi-square(6): mean 6, variance 12; the mean of 5000 within 4 standard errors (0.2)
    assert abs(values.mean() - 6.0) < 0.2
    assert np.isnan(nees(np.ones((1, 2)), np.zeros((1, 2, 2))))[0]


def test_chi2_band_holds_95_percent_of_synthetic_averages():
    # The average over M = 50 runs of chi-square(6) values at each of 4000 samples lies in
    # the 95% band with probability 0.95: over 4000 samples, 0.95 +- 0.0034 (1 sigma), so
    # +-0.015 is about 4.4 sigma.
    rng = np.random.default_rng(1)
    runs, samples = 50, 4000
    series = [rng.chisquare(6, samples) for _ in range(runs)]
    average, count = average_nees(series)
    lower, upper = chi2_band(6, count)
    assert np.all(count == runs)
    assert lower[0] == pytest.approx(chi2.ppf(0.025, 300) / 50)
    assert upper[0] == pytest.approx(chi2.ppf(0.975, 300) / 50)
    assert abs(fraction_inside(average, lower, upper) - 0.95) < 0.015
    # an overconfident filter (errors twice the stated sigma: NEES x 4) is never inside
    over, _ = average_nees([4.0 * s for s in series])
    assert fraction_inside(over, lower, upper) == 0.0


def test_average_nees_over_runs_of_different_lengths():
    average, count = average_nees([np.array([1.0, 2.0, 3.0]), np.array([3.0, np.nan])])
    assert list(count) == [2, 1, 1]
    assert list(average) == [2.0, 2.0, 3.0]
    lower, upper = chi2_band(6, count)
    assert lower[1] == pytest.approx(chi2.ppf(0.025, 6)) and upper[0] < chi2.ppf(0.975, 6)
