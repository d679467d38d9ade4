"""Evaluation campaigns: thousands of generated scenes, solved and judged, on one machine or a Dask cluster."""
