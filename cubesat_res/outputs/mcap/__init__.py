"""MCAP logs for Foxglove: the writer and one topic builder per command."""
