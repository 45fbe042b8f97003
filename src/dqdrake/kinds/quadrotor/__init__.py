"""The quadrotor manoeuvres (``kind: quadrotor``)."""

import dqdrake.quadrotor.scenario  # noqa: F401  (registers the kind)
