"""What is simulated: the scenario model and its TOML loading, camera, body, rig, postures,
trajectories, lighting, and the scene that steps them frame by frame.

The bottom layer: it imports nothing of ``handsim.render``, ``handsim.eval`` or the entry points.
"""
