"""The certificate's Python records against the Rust report types they read
(``_native.certificate_schema()``, generated from the Rust types): every record field is a
property of its Rust type, and every property the Rust type requires is a record field, so a
renamed, added or removed field on either side fails here."""

from __future__ import annotations

import dataclasses
from typing import Any

import pytest

from arcbiped import _native
from arcbiped.certificate import (
    Certificate,
    ContinuousCheck,
    GainPoint,
    MassBounds,
    RateCertificate,
    Spread,
    Step45,
    TheoremBounds,
)

#: Python record → the Rust type it reads.
RECORDS: dict[type, str] = {
    Certificate: "Certificate",
    RateCertificate: "RateCertificate",
    TheoremBounds: "TheoremBounds",
    MassBounds: "MassBounds",
    Spread: "Spread",
    Step45: "Step45",
    ContinuousCheck: "ContinuousCheck",
    GainPoint: "GainPoint",
}

#: Fields the bindings add beside the serialized report: the Markdown and JSON text of the
#: report, and each bound's V_t trace (numpy arrays).
ADDED_BY_BINDINGS = {"markdown", "report", "trace"}


def _keys(schema: dict[str, Any]) -> tuple[set[str], set[str]]:
    """(every property, the required ones) of a definition, flattened enums' variants
    included."""
    properties = set(schema.get("properties", {}))
    for key in ("allOf", "oneOf", "anyOf"):
        for variant in schema.get(key, []):
            properties |= set(variant.get("properties", {}))
    return properties, set(schema.get("required", []))


@pytest.mark.parametrize("record", list(RECORDS), ids=lambda r: r.__name__)
def test_record_fields_match_the_rust_type(record: type) -> None:
    definitions = _native.certificate_schema()
    properties, required = _keys(definitions[RECORDS[record]])
    fields = {f.name for f in dataclasses.fields(record)} - ADDED_BY_BINDINGS
    assert fields <= properties, f"not in Rust {RECORDS[record]}: {fields - properties}"
    assert required <= fields, f"not in {record.__name__}: {required - fields}"
