"""The window's state: the session value, its editable quantities, presets and seeds."""
