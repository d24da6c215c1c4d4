"""Experiments: each module runs one study and writes its figures and data."""
