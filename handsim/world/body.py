"""The seated user's body layout [m], relative to the face centre (y down in the image).

The world needs it to place the arm's shoulder and pivot; the renderer to draw the torso.
"""

from __future__ import annotations

#: Body layout [m] relative to the face centre (y down in the image): shoulder line below the
#: chin, half shoulder width (biacromial breadth ~0.36-0.41 m), neck width, where the right
#: (image-left) shoulder joint sits.
SHOULDER_DROP_M, SHOULDER_HALF_M, NECK_HALF_M = 0.20, 0.20, 0.055
RIGHT_SHOULDER_M = (-0.165, 0.23)
#: The arm's pivot in the image plane sits lower, at the armpit: a planar chain cannot shorten
#: its upper arm when the elbow comes forward, so the sleeve is drawn from the true shoulder to
#: the simulated elbow and shows that foreshortening.
RIGHT_ARM_PIVOT_M = (-0.15, 0.36)
