"""One of the user's hands driven through a clip: its rig, wrist and roll targets, postures.

The targets are given in the rig's own frame (a right arm's). A left hand's drive holds the
``axis`` it is mirrored about (:mod:`handsim.world.mirror`): its rig runs on the reflected
targets and :attr:`HandDrive.pose` reflects the rig's pose back into the world.
"""

from __future__ import annotations

import numpy as np

from handsim.world.mirror import mirror_pose
from handsim.world.posture import POSTURES, curl_vector
from handsim.world.rig import HandPose, Rig


class HandDrive:
    """A rig moved one frame at a time along its targets, its posture schedule or curls.

    Parameters
    ----------
    rig : Rig
        The arm and hand, placed at the first targets.
    wrist, roll : ndarray
        (n, 2) wrist targets [m] and (n,) palm angles [rad] at every physics sub-step, in the
        rig's frame.
    postures : list of (first frame, posture name)
        The schedule; with ``curl`` the per-frame names of the fitted curls.
    curl : sequence of 5-tuples or None
        A replay's finger curls per frame, in place of the schedule's postures.
    axis : float or None
        For a left hand, the x [m] it is mirrored about; None for the right hand.
    """

    def __init__(self, rig: Rig, wrist: np.ndarray, roll: np.ndarray,
                 postures: list[tuple[int, str]], curl=None, axis: float | None = None) -> None:
        self.rig, self.wrist_targets, self.roll = rig, wrist, roll
        self.postures, self.curl, self.axis = postures, curl, axis
        self.frame = 0
        self.posture = postures[0][1]
        self._next_posture = 1
        rig.set_posture_now(self._targets(0))
        self.pose = self._world(rig.pose())

    def advance(self, substeps: int) -> None:
        """Move on one frame of ``substeps`` physics sub-steps."""
        self.frame += 1
        if self.curl is not None:
            self.posture = self.postures[self.frame][1]
            self.rig.set_posture(self._targets(self.frame))
        elif (self._next_posture < len(self.postures)
                and self.postures[self._next_posture][0] <= self.frame):
            self.posture = self.postures[self._next_posture][1]
            self.rig.set_posture(POSTURES[self.posture].vector())
            self._next_posture += 1
        sl = slice(self.frame * substeps, (self.frame + 1) * substeps)
        self.rig.step(self.wrist_targets[sl], self.roll[sl])
        self.pose = self._world(self.rig.pose())

    def velocity(self) -> np.ndarray:
        """(2,) the palm's velocity [m/s] in the world's hand plane (x right, y up)."""
        v = np.array(self.rig.palm.velocity, dtype=np.float64)
        if self.axis is not None:
            v[0] = -v[0]
        return v

    def _targets(self, frame: int) -> np.ndarray:
        """The rig's joint targets at ``frame``: a replay's fitted curls, or the posture's."""
        if self.curl is not None:
            return curl_vector(self.curl[min(frame, len(self.curl) - 1)])
        return POSTURES[self.postures[0][1]].vector()

    def _world(self, pose: HandPose) -> HandPose:
        return pose if self.axis is None else mirror_pose(pose, self.axis)
