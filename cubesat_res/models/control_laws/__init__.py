"""Control laws of the compiled right-hand side's control seam (one module a law)."""
