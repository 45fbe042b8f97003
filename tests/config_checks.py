"""What every configuration's ``check`` owes: a bad field raises ConfigError whose message
starts with the field's dotted path, under the section name the check is given (its usual
one by default)."""

import copy
import re

import pytest

from dqdrake.config import ConfigError


def assert_check_names_the_field(config, section: str, field_message: str) -> None:
    """``config.check()`` raises ConfigError starting ``<section>.<field_message>`` and
    ``config.check("parent[1]")`` one starting ``parent[1].<field_message>``
    (``field_message`` is a regular expression)."""
    for path, args in ((section, ()), ("parent[1]", ("parent[1]",))):
        with pytest.raises(ConfigError, match="^" + re.escape(f"{path}.") + field_message):
            copy.deepcopy(config).check(*args)
