"""A block run with the compiled kernels on or off (``dqdrake.compiled.ENABLED``, read at call
time), for tests that compare the two paths."""

import contextlib

import dqdrake.compiled


@contextlib.contextmanager
def kernels(enabled: bool):
    """The kernels ``enabled`` inside the block, as they were after it."""
    saved, dqdrake.compiled.ENABLED = dqdrake.compiled.ENABLED, enabled
    try:
        yield
    finally:
        dqdrake.compiled.ENABLED = saved
