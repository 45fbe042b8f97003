"""Initial conditions that live in the diagram, so that ``Simulator(diagram)`` starts a run
from a default context.

Drake runs a diagram's initialization events in two layers when a simulation starts: every
unrestricted update first (all computed from the default state, then applied), then every
discrete update (computed from the state the first layer left). Two helpers use them:

- :func:`set_initial_plant_state` (first layer): a MultibodyPlant starts at a given
  [q; v]. Joints carry default positions but no default velocities, so the plant declares an
  initialization event of its own that writes the whole state.
- :func:`hold_first_sample` (second layer): a library ``ZeroOrderHold`` starts holding its
  input at the start time instead of zeros, so that a system updated at the same instant reads
  the t0 sample. Its input is evaluated after the plants are initialised. Holds are all
  initialised at once, so a hold must not read another hold's t0 value (directly or through
  feedthrough systems).
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.primitives import ZeroOrderHold


def set_initial_plant_state(plant: MultibodyPlant, x0: np.ndarray) -> None:
    """Start ``plant`` (finalised; continuous or discrete) at x0 = [q; v] in every context
    a Simulator initialises; its default positions become q too (so that a default context,
    before initialization, shows the initial configuration)."""
    x0 = np.array(x0, dtype=float)
    n_q, n_v = plant.num_positions(), plant.num_velocities()
    if x0.shape != (n_q + n_v,):
        raise ValueError(f"x0 must hold {n_q + n_v} values [q; v], got shape {x0.shape}")
    if not np.all(np.isfinite(x0)):
        raise ValueError(f"x0 must be finite, got {x0.tolist()}")
    plant.SetDefaultPositions(x0[:n_q])
    discrete = plant.time_step() > 0.0

    def initialize(context, state) -> None:
        if discrete:
            state.get_mutable_discrete_state().get_mutable_vector(0).SetFromVector(x0)
        else:
            state.get_mutable_continuous_state().get_mutable_vector().SetFromVector(x0)

    plant.DeclareInitializationUnrestrictedUpdateEvent(initialize)


def hold_first_sample(hold: ZeroOrderHold) -> ZeroOrderHold:
    """Make a vector ``ZeroOrderHold`` start with its input sampled at initialization."""
    port = hold.get_input_port()

    def initialize(context, discrete_state) -> None:
        discrete_state.get_mutable_vector(0).SetFromVector(port.Eval(context))

    hold.DeclareInitializationDiscreteUpdateEvent(initialize)
    return hold
