"""The certificate's Python records are generated from the Rust report types
(``arcbiped/certificate_types.py`` from ``_native.certificate_schema()``): a Rust field added,
renamed or removed without regenerating the file fails here, and so does a record that no
longer reads what the native side writes."""

from __future__ import annotations

import dataclasses
import math
import typing
from typing import Literal

import pytest

from arcbiped import _codegen_records, _native
from arcbiped.certificate_types import GainPoint, Step45, TheoremBounds


def test_certificate_types_is_generated_from_the_current_schema() -> None:
    assert _codegen_records.TARGET.read_text() == _codegen_records.generate(), (
        "arcbiped/certificate_types.py is stale: run python -m arcbiped._codegen"
    )


@pytest.mark.parametrize("name", sorted(_native.certificate_schema()))
def test_every_required_rust_property_is_a_record_field(name: str) -> None:
    import arcbiped.certificate_types as records

    schema = _native.certificate_schema()[name]
    fields = {f.name for f in dataclasses.fields(getattr(records, name))}
    assert set(schema.get("required", [])) <= fields


def test_undefined_numbers_read_as_none_and_plain_nulls_as_nan() -> None:
    step = Step45.from_dict(
        {
            "k": 1,
            "dt": 0.4,
            "v_k": 1.0,
            "v_next": None,
            "delta": 0.5,
            "b": 0.1,
            "rhs": 0.6,
            "holds": True,
            "v_pre": math.nan,
            "v_pre_bound": 0.7,
        }
    )
    assert step.v_pre is None
    assert math.isnan(step.v_next)
    assert step.to_dict()["v_next"] is None


def test_a_tagged_union_is_flattened_into_its_tag_and_optional_variant_fields() -> None:
    hints = typing.get_type_hints(TheoremBounds)
    assert hints["rate"] == Literal["paper", "composite"]
    assert hints["mu"] == float | None
    assert hints["ultimate_bound"] == float | None


def test_derived_properties_come_from_the_hand_written_methods() -> None:
    point = GainPoint.from_dict(
        dict.fromkeys(
            (
                "omega",
                "k_xi",
                "paper_margin",
                "paper_sigma",
                "paper_delta",
                "composite_margin",
                "composite_sigma",
                "composite_delta",
            ),
            1.0,
        )
    )
    assert point.passes
    assert not dataclasses.replace(point, paper_margin=-1.0).passes
