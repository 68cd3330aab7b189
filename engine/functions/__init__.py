"""The tabulated-function model and its operations."""
