"""The generated typed setup (``arcbiped/setup_types.py``) matches the native schema: a Rust
setup field added without regenerating the file fails here."""

from __future__ import annotations

from arcbiped import _codegen


def test_setup_types_is_generated_from_the_current_schema() -> None:
    assert _codegen.TARGET.read_text() == _codegen.generate(), (
        "arcbiped/setup_types.py is stale: run python -m arcbiped._codegen"
    )
