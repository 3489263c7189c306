"""PNG/PDF/SVG charts, one module per command's figures."""
