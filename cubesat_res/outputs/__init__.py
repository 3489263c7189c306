"""Writers of results: MCAP logs, PNG charts, tables."""
