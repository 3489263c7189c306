"""Forked helper processes of a run (the MCAP encoder and the chart drawer)."""
