"""Panels and plots: each subscribes to the state and to results, none imports the window."""
