"""Instant analytic models: dimensionless groups, regimes, the three-zone flow pattern, scalings."""
