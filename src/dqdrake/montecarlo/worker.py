"""One run of a campaign, as a worker executes it (in a local process or on a Dask worker).

Input: a :class:`~dqdrake.montecarlo.campaign.Campaign` and a run index.
Output: the run's row, a JSON-ready dict: ``run``, ``seed``, ``status`` ("completed",
"stopped", or "failed" when the dispersed scenario is invalid or the run raised), ``reason``,
``sim_time_s``, ``wall_time_s``, ``dispersion`` ({path: drawn value}) and ``metrics``; for a
NEES study also ``nees`` ({"t": times from the start [s], "nees": e^T P^-1 e of the 6-vector
pose error}). The logs stay in the worker (only the NEES series is reduced from them).

:func:`dispersed_scenario` gives the scenario of one run alone (to reproduce or inspect it).
A campaign that passed :func:`~dqdrake.montecarlo.campaign.check_campaign` has "failed" rows
only when a normal draw lands beyond the checked sigmas, when entries that pass alone combine
into an invalid scenario, or when a run raises.
"""

from __future__ import annotations

import math
import time

import numpy as np

from dqdrake.montecarlo.campaign import Campaign, nominal_scenario
from dqdrake.montecarlo.dispersion import (
    DispersionError,
    apply_values,
    draw_dispersions,
    run_seed,
)


def dispersed_scenario(campaign: Campaign, run: int):
    """(scenario, drawn values) of run ``run``: the campaign's nominal scenario (the overrides,
    and its ``duration`` as ``simulation.duration``), the draws applied, the seed set, and
    validated again. The one way to get a run's scenario: ``simulate(scenario)`` gives the
    run's row, and ``dqdrake run`` on it the run's full outputs."""
    from dqdrake.scenario.registry import kind_of

    scenario = nominal_scenario(campaign)
    values = draw_dispersions(scenario, list(campaign.dispersions), campaign.base_seed, run)
    apply_values(scenario, values)
    scenario.seed = run_seed(campaign.base_seed, run)
    kind_of(scenario).validate(scenario)
    return scenario, values


def _finite(x) -> float | None:
    return float(x) if x is not None and math.isfinite(x) else None


def nees_series(result, covariances: np.ndarray) -> dict:
    """The pose NEES of a run (see :mod:`dqdrake.montecarlo.stats`) at its log samples."""
    from dqdrake.estimation.dq_mekf import pose_error
    from dqdrake.montecarlo.stats import nees

    e = np.array(
        [
            pose_error(q_hat, q)
            for q_hat, q in zip(
                result.logs["pose_estimate"], result.logs["truth_pose"], strict=True
            )
        ]
    ).reshape(-1, 6)
    t = result.times - (result.times[0] if len(result.times) else 0.0)
    return {"t": [float(x) for x in t], "nees": [_finite(x) for x in nees(e, covariances)]}


def run_one(campaign: Campaign, run: int) -> dict:
    """Runs ``run`` of ``campaign`` and returns its row (never raises for a run's own
    failure: an invalid dispersed scenario or an exception is a "failed" row)."""
    from dqdrake.config import ConfigError
    from dqdrake.scenario import simulate

    wall = time.perf_counter()
    row: dict = {"run": run, "seed": run_seed(campaign.base_seed, run)}
    try:
        scenario, values = dispersed_scenario(campaign, run)
    except (ConfigError, DispersionError, ValueError) as error:
        row.update(status="failed", reason=f"invalid dispersed scenario: {error}")
        row.update(sim_time_s=0.0, wall_time_s=round(time.perf_counter() - wall, 3))
        row.update(dispersion={}, metrics={})
        return row
    row["dispersion"] = values
    try:
        if campaign.nees is not None:
            from dqdrake.montecarlo.probe import simulate_with_pose_covariance

            result, P = simulate_with_pose_covariance(scenario)
        else:
            result = simulate(scenario)
    except Exception as error:  # a run's own failure, recorded in its row
        row.update(status="failed", reason=f"{type(error).__name__}: {error}")
        row.update(sim_time_s=0.0, wall_time_s=round(time.perf_counter() - wall, 3), metrics={})
        return row
    row.update(
        status=result.status,
        reason=result.reason,
        sim_time_s=result.sim_time_s,
        wall_time_s=round(time.perf_counter() - wall, 3),
        metrics={k: _finite(v) for k, v in result.metrics.items()},
    )
    if campaign.nees is not None:
        row["nees"] = nees_series(result, P)
    return row
