"""One package per scenario kind, each with the same files (``schema``, ``build``,
``metrics``, ``outputs``) and registering itself with
:func:`dqdrake.scenario.kinds.register_kind` when imported. The scenario registry imports every
package found here, so a new kind is a new package here and nothing else."""
