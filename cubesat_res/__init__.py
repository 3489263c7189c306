"""cubesat-res: resonance analysis of aerodynamically stabilised CubeSats."""

__version__ = "0.1.0"
