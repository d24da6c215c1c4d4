"""Typed setup objects ↔ plain value trees (dicts, lists, numbers), driven by the dataclasses'
type hints alone: no field name or default is written here.

A variant of a tagged union (``Dopri5``, ``Sampled``, …) carries ``TAG = (key, value)``; a
tree is turned into the union member whose tag it names. Lists become tuples (so the frozen
objects are hashable and compare by value) and tuples lists again.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from functools import cache
from typing import Any

__all__ = ["from_tree", "to_tree"]


@cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _freeze(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_freeze(v) for v in value)
    return value


def from_tree(hint: Any, value: Any) -> Any:
    """The typed object of ``value`` for the type ``hint`` (a dataclass, a union, a plain type)."""
    if isinstance(hint, type) and dataclasses.is_dataclass(hint):
        tag = getattr(hint, "TAG", None)
        hints = _hints(hint)
        kwargs = {
            f.name: from_tree(hints[f.name], value[f.name])
            for f in dataclasses.fields(hint)
            if tag is None or f.name != tag[0]
        }
        return hint(**kwargs)
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        members = typing.get_args(hint)
        if value is None and type(None) in members:
            return None
        for member in members:
            tag = getattr(member, "TAG", None)
            if tag is not None and isinstance(value, dict) and value.get(tag[0]) == tag[1]:
                return from_tree(member, value)
            if isinstance(member, type) and dataclasses.is_dataclass(member) and tag is None:
                return from_tree(member, value)
    return _freeze(value)


def to_tree(obj: Any) -> Any:
    """The plain tree of a typed object (the form ``_native.normalize_setup`` reads)."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out: dict[str, Any] = {}
        tag = getattr(obj, "TAG", None)
        if tag is not None:
            out[tag[0]] = tag[1]
        for f in dataclasses.fields(obj):
            out[f.name] = to_tree(getattr(obj, f.name))
        return out
    if isinstance(obj, (tuple, list)):
        return [to_tree(v) for v in obj]
    return obj
