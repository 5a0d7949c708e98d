"""Trackers on live input: camera, network stream, video and folder sources, the live loop that
writes the trajectory CSV, the view server with its status page, HandVu-like auto-start and the
overlay drawing.

Imports the algorithms in ``tracker``; the algorithms never import it, nor anything of handsim.
"""
