"""Glue between the package and OMPL: state/path conversion, validity and motion adapters,
spaces."""
