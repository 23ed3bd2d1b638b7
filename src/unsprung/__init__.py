"""unsprung: a MuJoCo-based ride-comfort simulator for in-wheel-motor (IWM) cars.

The package reproduces and extends a study of mixed Skyhook / Unsprung Negative Skyhook
suspension control (quarter car and full car on Gerotek-style roads), scored by ISO 2631
weighted vibration doses. SI units throughout; see ``docs/conventions.md``.
"""

__version__ = "0.1.0"
