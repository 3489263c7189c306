"""Analyses built on ``models``: they return result objects and know nothing of files."""
