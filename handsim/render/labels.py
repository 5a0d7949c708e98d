"""Values of the ground-truth label image: what each pixel of a frame shows.

0 background, 1 hand (palm, fingers, thumb), 2 arm skin, 3 face and neck skin, 4 other skin (a
second person), 5 clothing, hair and objects.
"""

from __future__ import annotations

BACKGROUND, HAND, ARM_SKIN, FACE_SKIN, OTHER_SKIN, CLOTHING = 0, 1, 2, 3, 4, 5
