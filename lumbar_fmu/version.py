"""The package version (read by the build backend and written into every FMU)."""
__version__ = "0.3.0"
