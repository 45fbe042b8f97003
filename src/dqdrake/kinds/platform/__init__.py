"""The platform experiments of §6.7 (``kind: platform``)."""

import dqdrake.platform.experiment  # noqa: F401  (registers the kind)
