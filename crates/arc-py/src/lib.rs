//! arcbiped native bindings (built by maturin).
