"""Scoring and everything around it: the score, the bench, reports, truth-file formats, mask
files, clip writing and clip scoring, and the paper's published numbers.

May use the environment (``handsim.env``) and the layers below it; nothing below imports it.
"""
