"""Inputs from outside: real videos and image folders fitted to the simulator's frame, plates
(a real room to draw over) with what the hand takes from them (faces in them are found by
:mod:`tracker.face`).

Imports ``handsim.world``; never ``handsim.render``, ``handsim.eval`` or the entry points.
"""
