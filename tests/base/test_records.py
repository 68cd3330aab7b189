"""``ressort.base.records.record`` behaves as ``dataclass`` does for eq, repr and hash."""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from ressort.base.records import record


def _pair(**options):
    """The same class made by ``dataclass`` and by ``record``."""
    def body():
        class Sample:
            a: int
            b: list = field(default_factory=list)
            hidden: str = field(default="h", repr=False)
            ignored: float = field(default=0.0, compare=False)
        return Sample

    return dataclass(body(), **options), record(body(), **options)


@pytest.mark.parametrize("options", [{}, {"kw_only": True}, {"slots": True}])
def test_eq_repr_and_hash_are_the_dataclass_ones(options):
    plain, shared = _pair(**options)
    for kind in (plain, shared):
        x, y = kind(a=1, b=[2]), kind(a=1, b=[2], ignored=5.0)
        assert x == y and x != kind(a=2) and x != 1 and (x == 1) is False
        with pytest.raises(TypeError):
            hash(x)
    assert repr(shared(a=1, b=[2])) == repr(plain(a=1, b=[2])).replace(
        plain.__qualname__, shared.__qualname__)
    assert repr(shared(a=1)) == "_pair.<locals>.body.<locals>.Sample(a=1, b=[], ignored=0.0)"


def test_a_class_keeps_what_it_writes_itself_and_subclasses_compare_by_class():
    @record
    class Base:
        a: int

        def __repr__(self) -> str:
            return "base"

        def __hash__(self) -> int:
            return 7

    @record
    class Child(Base):
        b: int = 0

    assert repr(Base(1)) == "base" and hash(Base(1)) == 7
    assert Child(1, 2) == Child(1, 2) and Child(1) != Base(1)
    assert repr(Child(1, 2)) == "test_a_class_keeps_what_it_writes_itself_and_subclasses_" \
        "compare_by_class.<locals>.Child(a=1, b=2)"
    cyclic = Child(1, [])
    cyclic.b.append(cyclic)
    assert repr(cyclic).endswith("Child(a=1, b=[...])")
    with pytest.raises(TypeError):
        record(eq=False)


@pytest.mark.parametrize("options", [{"frozen": True}, {"frozen": True, "slots": True}])
def test_a_frozen_record_hashes_and_refuses_changes_as_a_frozen_dataclass(options):
    from dataclasses import FrozenInstanceError

    plain, shared = _pair(**options)
    for kind in (plain, shared):
        x = kind(a=1, b=(2,), ignored=3.0)
        assert hash(x) == hash((1, (2,), "h")) == hash(kind(a=1, b=(2,)))
        assert x == kind(a=1, b=(2,)) and {x: 1}[kind(a=1, b=(2,))] == 1
        with pytest.raises(FrozenInstanceError):
            x.a = 2
    assert repr(shared(a=1)) == repr(plain(a=1))
