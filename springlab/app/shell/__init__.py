"""The window that assembles the declared panels, actions and workspaces."""
