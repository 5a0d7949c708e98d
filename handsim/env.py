"""The Gymnasium environment: a webcam clip of a hand passing a face, with exact ground truth."""

from __future__ import annotations

import copy
import functools
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from handsim import episode
from handsim.action import check_action, real_array
from handsim.errors import HandsimError
from handsim.io.plate import Plate, load_plate
from handsim.render import ground_truth as gt
from handsim.render import truth_view
from handsim.render.renderer import Renderer
from handsim.world.camera import FRAME_H, FRAME_W
from handsim.world.sampling import sample_scenario
from handsim.world.scenario import Scenario, load_scenario, scenario_to_dict
from handsim.world.scene import Scene

DEFAULT_SCENARIO = "quick/001"
RANDOM = "random"  # the scenario argument that draws a fresh scenario at each reset


class HandTrackingEnv(gym.Env):
    """
    ## Description
    Each episode is one simulated 640x480 webcam clip of a seated user moving an articulated,
    skin-coloured right hand (pymunk physics) past their own textured face, over a bare or
    sleeved forearm, among office clutter, under drifting light, with sensor noise and motion
    blur: the hard cases of Chen et al. 2014 (HTFOA), Table 1. The agent is a hand tracker: it
    sees each frame and answers with its estimate of the hand centroid.

    ## Observation Space
    `Box(0, 255, (480, 640, 3), uint8)`: the RGB frame.

    ## Action Space
    `Box([0, 0], [640, 480], (2,), float32)`: the tracker's estimate (x, y) [px] of the hand
    centroid in the observation it was last given. An action outside the space raises
    `ValueError`.

    ## Rewards
    1.0 if the action lies on a hand pixel of that observation (wrist and arm are not hand),
    else 0.0: the strict ``mask`` criterion. With ``reward="hull"`` the action only has to lie
    inside the convex hull of the visible hand (between two fingers counts), the criterion
    ``handtrack bench`` scores by default, as the paper's authors judged by eye.

    ## Starting State
    The first frame of the scenario: the hand held still beside the face, fully visible.

    ## Episode End
    `terminated` at the scenario's last frame (`scenario.frames - 1`); never truncated.

    ## Info
    Every `reset` and `step` returns, for the observation returned with it:
    - `frame` (int): frame index, 0 at reset.
    - `hand_centroid` (float64 (2,), px): centroid (x, y) of the visible hand pixels; NaN if none.
    - `hand_bbox` (int64 (4,), px): (x, y, w, h) of the visible hand pixels; zeros if none.
    - `hand_visible_fraction` (float): visible hand pixels over all hand pixels (the hand may
      leave the frame).
    - `over_face` (bool): at least 10 % of the visible hand covers face or neck skin.
    - `posture` (str): the posture the hand is driven toward (open, spread, relaxed, fist,
      point, pinch, thumb_up).
    - `hand_velocity` (float64 (2,), px/frame): change of `hand_centroid` since the last frame.
    - `on_hand` (bool): whether the action just scored was on the hand (False at reset).
    - `light_gain` (float): the room's light level in this frame (1 = nominal).
    - `camera_exposure` (float) and `camera_gain` (float): the camera's exposure (share of the
      frame time; the motion blur's length) and analogue gain in this frame, as its automatic
      exposure set them for the light (`handsim.world.exposure`).
    - `hand_keypoints` (float64 (21, 2), px): the hand's 21 keypoints in MediaPipe's order (0
      wrist; 1-4 thumb CMC, MCP, IP, tip; 5-8 index MCP, PIP, DIP, tip; 9-12 middle; 13-16
      ring; 17-20 little), where the hand was drawn (also outside the frame).
    - `hand_keypoints_visible` (bool (21,)): each keypoint inside the frame and not covered by
      another part of the hand.
    - `scenario` (str) and `type` (str): the scenario's name and its Table 1 type id.
    - `scenario_params` (dict, at `reset` only): the episode's scenario as a plain mapping that
      loads back as a scenario file (`handsim.world.scenario.parse_scenario`, or written as
      TOML); for `scenario="random"` the scenario drawn for this episode.
    In scenarios with the user's other hand (``scene.other_hand`` "still" or "moving"), the
    same for it, whose truth is drawn in depth order with the target's (each hand's visible
    pixels are those the other does not cover; a hand behind the other is less visible):
    - `other_hand_centroid` (float64 (2,), px): centroid of its visible pixels; where none is
      visible (lowered out of the frame, or wholly behind the target), of its keypoints, so
      that it is never NaN (`other_hand_visible_fraction` says whether it is seen).
    - `other_hand_bbox` (int64 (4,)), `other_hand_visible_fraction` (float),
      `other_hand_keypoints` (float64 (21, 2)) and `other_hand_keypoints_visible` (bool (21,)):
      as the target's.
    `env.unwrapped.ground_truth()` returns the current frame's hand mask ((480, 640) bool) and
    label image ((480, 640) uint8: 0 background, 1 hand, 2 arm skin, 3 face and neck skin,
    4 other skin, 5 clothing, hair and objects, 6 the user's other hand), and
    `other_hand_mask()` the other hand's mask. All arrays are fresh copies.

    ## Arguments
    - `scenario`: a shipped name (`quick/001`, `table1/011-3`, `extra/low_light`), a path to a
      TOML file, a :class:`handsim.world.scenario.Scenario`, or `"random"`: a fresh scenario
      at every `reset(seed=...)`, every factor drawn from its documented range
      (:func:`handsim.sample_scenario`); `reset(options={"factors": {"speed_mps": 1.5}})` fixes
      some (an error on an env with a fixed scenario). Default `quick/001`.
    - `reward`: `"mask"` (default) or `"hull"` (see Rewards).
    - `render_mode`: `None` or `"rgb_array"` (the frame with the ground truth and the last
      action drawn over it).
    - `plate`: a measured :class:`handsim.io.plate.Plate` to draw over, in place of the
      scenario's own `scene.plate` (read once, at construction). Over a plate the still part
      of each frame is the real clip, labelled face in its face box and background elsewhere.

    ## Copies
    `copy.deepcopy(env)` and `pickle` replay the episode (:mod:`handsim.episode`): the copy goes
    on with the same frames, info and truth, bit for bit, or is refused in one line.

    ## Version History
    - v1: replays (twins of real clips), near hands, lens distortion, coloured light, walkers.
      `handsim/HandTrackingRandom-v1` is v1 with `scenario="random"`. v0: the first version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario: str | Scenario = DEFAULT_SCENARIO,
                 render_mode: str | None = None, reward: str = "mask",
                 plate: Plate | None = None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise HandsimError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if reward not in gt.CRITERIA:
            raise HandsimError(f"reward must be one of {', '.join(gt.CRITERIA)}, got {reward!r}")
        self.reward = reward
        self.random = isinstance(scenario, str) and scenario == RANDOM
        self.scenario = sample_scenario(np.random.default_rng(0)) if self.random \
            else load_scenario(scenario)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": self.scenario.camera.fps}
        self.observation_space = spaces.Box(0, 255, (FRAME_H, FRAME_W, 3), np.uint8)
        self.action_space = spaces.Box(np.array([0, 0], np.float32),
                                       np.array([FRAME_W, FRAME_H], np.float32), dtype=np.float32)
        self._scene: Scene | None = None
        self._renderer: Renderer | None = None
        # The plate is read and measured once: it is the same for every episode and seed.
        self.plate = plate if plate is not None or self.scenario.scene.plate is None \
            else load_plate(self.scenario.scene)
        self._live: tuple[np.ndarray, np.ndarray] | None = None
        self._episode: episode.Episode | None = None
        self._last_action: np.ndarray | None = None

    # -- Gymnasium API --------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        options = dict(options or {})
        fixed = options.pop("factors", None)
        if options:  # an ignored option would be a silent mistake
            raise HandsimError(f"reset() takes only the option 'factors', got {sorted(options)}")
        if fixed is not None and not self.random:
            raise HandsimError("options={'factors': ...} needs scenario='random'; this env plays "
                               f"the fixed scenario {self.scenario.name!r}")
        if fixed is not None and not isinstance(fixed, dict):
            raise HandsimError("options['factors'] must be a dict such as {'speed_mps': 1.5}")
        super().reset(seed=seed)
        obs = self._begin(fixed)
        info = self._info(on_hand=False, velocity=np.zeros(2))
        info["scenario_params"] = scenario_to_dict(self.scenario)
        return obs, info

    def step(self, action):
        if self._scene is None:
            raise HandsimError("call reset() before step()")
        if self._scene.frame >= self._scene.last_frame:
            raise HandsimError(f"the episode ended at frame {self._scene.last_frame}; "
                               "call reset() to start again")
        point = check_action(action, FRAME_W, FRAME_H)
        hit = self._contains(point, self.reward)
        self._last_action = point
        before = np.array(self._truth.centroid)
        obs = self._advance()
        after = np.array(self._truth.centroid)
        velocity = after - before if np.all(np.isfinite([*before, *after])) else np.zeros(2)
        terminated = self._scene.frame >= self._scene.last_frame
        return obs, float(hit), terminated, False, self._info(on_hand=hit, velocity=velocity)

    def render(self):
        if self.render_mode != "rgb_array" or self._scene is None:
            return None
        return truth_view.overlay(self._frame, self._truth, self._other, self._last_action,
                                  f"{self.scenario.name} #{self._scene.frame} "
                                  f"{self._scene.posture}")

    def feed(self, frame: np.ndarray, face_box: np.ndarray) -> None:
        """Over a plate: draw the next observation over this camera ``frame`` (fitted to
        640x480) with the face at ``face_box`` (x, y, w, h), in place of the plate's own frame
        (``handtrack track --augment``: the simulated hand over a live webcam)."""
        if self.plate is None:
            raise HandsimError("feed() needs an env over a plate (scene.plate, or plate=...)")
        self._live = (np.asarray(frame, np.uint8), np.asarray(face_box, float))

    # -- copies ---------------------------------------------------------------------------------
    def __reduce__(self):
        return episode.rebuild, (episode.recipe(self),)

    def __deepcopy__(self, memo):
        return episode.rebuild(copy.deepcopy(episode.recipe(self), memo))

    def _constructor_args(self) -> tuple:  # as a copy is made: what the episode starts from
        return RANDOM if self.random else self.scenario, self.render_mode, self.reward, self.plate

    # -- ground truth ---------------------------------------------------------------------------
    def ground_truth(self) -> tuple[np.ndarray, np.ndarray]:
        """(hand mask (H, W) bool, label image (H, W) uint8) of the current frame, fresh copies."""
        return self.hand_mask(), self._renderer.label_image(self._layer, self._other_layer)

    def hand_mask(self) -> np.ndarray:
        """(H, W) bool hand mask of the current frame (without the label image's cost)."""
        if self._scene is None:
            raise HandsimError("call reset() before ground_truth() or hand_mask()")
        return gt.full_mask(self._truth, self._frame.shape[:2])

    def other_hand_mask(self) -> np.ndarray:
        """(H, W) bool mask of the user's other hand in the current frame (all False where the
        scenario has none, ``scene.other_hand = "off"``)."""
        if self._scene is None:
            raise HandsimError("call reset() before other_hand_mask()")
        if self._other is None:
            return np.zeros(self._frame.shape[:2], bool)
        return gt.full_mask(self._other, self._frame.shape[:2])

    def hand_contains(self, points: np.ndarray, criterion: str = "mask") -> np.ndarray:
        """(N,) bool: which (N, 2) points [px] are on the hand of the current frame.

        ``criterion`` ``"mask"``: on a hand pixel; ``"hull"``: inside the convex hull of the
        visible hand. A point with a NaN or infinite coordinate is on neither (False).
        """
        if self._scene is None:
            raise HandsimError("call reset() before hand_contains()")
        if criterion not in gt.CRITERIA:
            raise HandsimError(f"criterion must be one of {', '.join(gt.CRITERIA)}, got "
                               f"{criterion!r}")
        pts = real_array(points, "points")
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise HandsimError(f"points must be an (N, 2) array of (x, y) pixels, got shape "
                               f"{pts.shape}")
        return np.array([bool(np.all(np.isfinite(p))) and self._contains(p, criterion)
                         for p in pts], bool)

    def hand_hull(self) -> np.ndarray | None:
        """(K, 1, 2) int32 convex hull of the current frame's visible hand [px], None if unseen;
        made once a frame, when first asked (the ``hull`` criterion and the bench's strips)."""
        if self._hull is None:
            self._hull = (gt.hand_hull(self._truth),)
        return self._hull[0]

    def _contains(self, point: np.ndarray, criterion: str) -> bool:
        if criterion == "mask":
            return gt.on_hand(self._truth, point)
        return gt.in_hull(self.hand_hull(), point)

    # -- internals ------------------------------------------------------------------------------
    def _begin(self, fixed: dict | None) -> np.ndarray:
        """Start an episode from ``np_random`` as it is (after seeding); its first frame."""
        ep = episode.Episode(copy.deepcopy(self.np_random), self._np_random_seed,
                             copy.deepcopy(fixed))
        if self.random:
            self.scenario = sample_scenario(self.np_random, **(fixed or {}))
        self._scene = Scene(self.scenario, self.np_random,
                            None if self.plate is None else self.plate.track)
        self._renderer = Renderer(self._scene, self.np_random, self.plate)
        self._truth, self._episode = None, ep
        self._last_action = None
        return self._observe()

    def _advance(self) -> np.ndarray:
        """The world one frame on; its frame."""
        self._scene.advance()
        self._episode.steps += 1
        return self._observe()

    def _observe(self) -> np.ndarray:
        velocity = self._scene.image_velocity()
        exposure = self._scene.camera_state()[0]  # the auto-exposure lengthens it in dim light
        frame, layer = self._renderer.render(self.np_random, tuple(velocity * exposure),
                                             self._live)
        self._episode.fed |= self._live is not None
        self._episode.rng_state = self.np_random.bit_generator.state
        self._live = None
        self._frame, self._layer = frame, layer
        behind = functools.partial(self._renderer.background_crop, layer.head_offset)
        self._truth = gt.hand_truth(layer, behind, frame.shape[:2])
        self._other_layer = other = self._renderer.other_truth
        self._other = None if other is None else gt.hand_truth(other, behind, frame.shape[:2])
        self._hull = None
        return frame.copy()

    def _info(self, *, on_hand: bool, velocity: np.ndarray) -> dict[str, Any]:
        t = self._truth
        exposure, gain = self._scene.camera_state()
        info = {
            "frame": int(self._scene.frame),
            **truth_view.hand_info(t, self._layer, self._frame.shape[:2]),
            "over_face": bool(t.over_face),
            "posture": self._scene.posture,
            "hand_velocity": np.asarray(velocity, dtype=np.float64).copy(),
            "on_hand": bool(on_hand),
            "light_gain": float(self._scene.lighting.gain[self._scene.frame]),
            "camera_exposure": exposure,
            "camera_gain": gain,
            "scenario": self.scenario.name,
            "type": self.scenario.type,
        }
        if self._other is not None:  # the other hand's, never NaN (see the class docstring)
            info.update(truth_view.hand_info(self._other, self._other_layer,
                                             self._frame.shape[:2], "other_hand_", True))
        return info
