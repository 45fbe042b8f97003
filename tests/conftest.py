"""Hypothesis runs derandomised, so CI is reproducible; explore with --hypothesis-seed=N or
HYPOTHESIS_PROFILE=explore (random, 10x the examples)."""

import os

from hypothesis import settings

settings.register_profile("default", max_examples=40, derandomize=True, deadline=None)
settings.register_profile("explore", max_examples=400, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
