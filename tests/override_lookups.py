"""A subclass of a system class that counts the lookups of one attribute: pybind11 looks a
virtual method's Python override up by name at every call from C++, unless it has learnt that
the class has none (which it remembers per class)."""


def counting_lookups(base, name: str):
    """A subclass of ``base`` whose class attribute ``lookups`` counts how often ``name`` is
    looked up on its instances."""

    class Counting(base):
        lookups = 0

        def __getattribute__(self, attribute):
            if attribute == name:
                Counting.lookups += 1
            return super().__getattribute__(attribute)

    return Counting
