"""How a frame looks, and the ground truth drawn with it: renderer (static layers, arm and
hand, details, motion blur), people, background, skin, textures, shading, sensor, truth.

Imports ``handsim.world``; never ``handsim.eval`` or the entry points.
"""
