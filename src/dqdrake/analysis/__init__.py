"""Metrics, plots and replay of simulation logs."""

from dqdrake.analysis.metrics import pose_tracking_metrics, tracking_errors

__all__ = ["pose_tracking_metrics", "tracking_errors"]
