"""Sessions on disk, recovery files and exports."""
