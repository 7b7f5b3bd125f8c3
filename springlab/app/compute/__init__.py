"""Turning state into results: the engine and the products it computes, inline or in its one pool."""
