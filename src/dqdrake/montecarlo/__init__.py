"""Monte Carlo campaigns over a scenario: dispersions, a local process pool or a Dask cluster,
resumable results, percentiles, histograms, and the DQ-MEKF's NEES consistency test.

Input: a campaign file (:mod:`dqdrake.montecarlo.campaign`) or a scenario file.
Outputs (under ``--out``): ``runs.jsonl``, ``runs.csv``, ``percentiles.json``,
``histograms/*.png``, ``summary.json``, and for a NEES study ``nees.png`` and ``nees.npz``
(:mod:`dqdrake.montecarlo.runner`).

The functional core (draws, dispersion, statistics) needs no Drake; loading a campaign checks
it against the scenario's validation (every value its dispersions can draw, its overrides and
duration) before any run, and the worker and the runner import the simulator on first use.
"""

from dqdrake.montecarlo.campaign import (
    Campaign,
    CampaignError,
    campaign_from_scenario,
    check_campaign,
    load_campaign,
)
from dqdrake.montecarlo.dispersion import Dispersion, DispersionError, draw_dispersions, run_seed
from dqdrake.montecarlo.stats import average_nees, chi2_band, fraction_inside, percentile_table

__all__ = [
    "Campaign",
    "CampaignError",
    "Dispersion",
    "DispersionError",
    "average_nees",
    "campaign_from_scenario",
    "check_campaign",
    "chi2_band",
    "draw_dispersions",
    "fraction_inside",
    "load_campaign",
    "percentile_table",
    "run_seed",
]
