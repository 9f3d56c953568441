"""Plots of scenarios and plans (matplotlib, the ``plot`` extra, imported lazily)."""
