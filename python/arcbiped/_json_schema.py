"""What the two generators of :mod:`arcbiped._codegen` share in reading a JSON schema (schemars'
output for the Rust types): the Python name of a scalar type and of a ``$ref``."""

from __future__ import annotations

from typing import Any

#: JSON-schema scalar ``type`` → Python annotation.
SCALAR_TYPES = {"number": "float", "integer": "int", "boolean": "bool", "string": "str"}


def ref_name(s: dict[str, Any]) -> str | None:
    """The definition name a ``{"$ref": "#/$defs/Name"}`` schema points to (None if no ref)."""
    ref = s.get("$ref")
    return None if ref is None else str(ref).rsplit("/", 1)[-1]
