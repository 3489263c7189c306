"""Text, CSV and JSON reports and summaries, one module per command."""
