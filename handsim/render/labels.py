"""Values of the ground-truth label image: what each pixel of a frame shows.

0 background, 1 hand (palm, fingers, thumb), 2 arm skin, 3 face and neck skin, 4 other skin (a
second person), 5 clothing, hair and objects, 6 the user's other hand (the target's twin
distractor; its arm is arm skin or clothing like the target's).
"""

from __future__ import annotations

BACKGROUND, HAND, ARM_SKIN, FACE_SKIN, OTHER_SKIN, CLOTHING, OTHER_HAND = 0, 1, 2, 3, 4, 5, 6
