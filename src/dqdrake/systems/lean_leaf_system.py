"""The base of every Python system here: pydrake's LeafSystem, its witness query kept in C++.

After every unrestricted update (a discrete MultibodyPlant's every step), Drake's Simulator asks
each leaf system of the diagram for its witness functions. A Python subclass of pydrake's
``LeafSystem`` answers through pybind11's override lookup, and because pydrake binds no
``DoGetWitnessFunctions`` in Python, pybind11 cannot remember that the class does not override
it: it looks the name up on the Python object at every query, about 1.1 us per system per plant
step (a C++ system's query costs about 0.1 us). For the 14 Python systems of the §6.7.4 loop on
its 500 Hz plant that was 8 ms per simulated second, 8% of the loop.

:class:`LeanLeafSystem_` binds that name to the C++ ``GetWitnessFunctions``. pybind11 takes a
C++ function under the overridable name as "not overridden in Python" and remembers it per
class, so the query never enters Python and returns what Drake's default does (no witnesses).
A subclass that has witness functions overrides ``DoGetWitnessFunctions`` as usual and is
asked in Python as before. ``LeanLeafSystem`` is the float instantiation; scalar-convertible
systems derive from ``LeanLeafSystem_[T]`` inside their ``TemplateSystem`` definition.
"""

from __future__ import annotations

from pydrake.autodiffutils import AutoDiffXd
from pydrake.common.cpp_template import TemplateClass
from pydrake.symbolic import Expression
from pydrake.systems.framework import LeafSystem_

LeanLeafSystem_ = TemplateClass("LeanLeafSystem_")


def _instantiate(T):
    base = LeafSystem_[T]
    return type(
        "LeanLeafSystem",
        (base,),
        {
            "DoGetWitnessFunctions": base.GetWitnessFunctions,
            "__doc__": f"pydrake's LeafSystem_[{T.__name__}], its witness query kept in C++ "
            "(a subclass with witness functions overrides DoGetWitnessFunctions).",
        },
    )


LeanLeafSystem_.add_instantiations(
    lambda param: _instantiate(*param), [(float,), (AutoDiffXd,), (Expression,)]
)
LeanLeafSystem = LeanLeafSystem_[float]

__all__ = ["LeanLeafSystem", "LeanLeafSystem_"]
