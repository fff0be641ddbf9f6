"""railride: frequency-domain ride comfort of railway vehicles with flexible car bodies."""

__version__ = "0.2.0"
