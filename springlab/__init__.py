"""SpringLab: an instrument for exploring mechanical vibrations."""

__version__ = "0.1.0"
