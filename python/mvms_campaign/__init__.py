"""Runs an mvms campaign on a Dask cluster (docs/campaigns.md, "On a cluster")."""

from .runner import run_campaign

__all__ = ["run_campaign"]
