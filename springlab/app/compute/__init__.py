"""Turning state into results: the redraw scheduler, seed runs and background jobs."""
