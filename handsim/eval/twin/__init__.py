"""Twins of real clips: a scenario that replays a real clip in the simulator.

:mod:`~.clip` reads a real clip into the simulator's 640x480 frame (its truth and landmarks
mapped with it), :mod:`~.fit` fits the hand's path, palm direction, finger curls, size and the
face from them, :mod:`~.photometry` measures the light, noise and blur, :mod:`~.make` makes the
scenario and :mod:`~.writer` writes it as TOML (``handtrack twin``).
"""
