"""Follow-the-Gap adapted to follow the path (``strategy="follow_the_gap"``), the reactive gap
follower taught in the F1TENTH course, beside the seed's modes and the costmap strategy.

F1TENTH's gap follower, per scan: find the nearest reading and clear a *safety bubble* around
it, find the widest *gap* (run of free beams) and steer toward its best point, slowing down when
the gap is shallow. On a path it only diverts while the path ahead is obstructed:

* detection is the other strategies' (:class:`ppbook.replanner.PathWatch`): a scan point on
  the path ahead within ``detect_distance`` starts a diversion (mode 1; no stop for a sudden
  obstacle: the follower is reactive);
* each step: beams within the bubble of the nearest point (``clearance`` + half the robot's
  width around it) and beams that do not see past one step + ``clearance`` are closed, each
  blocking reading narrowing the gaps by ``clearance`` (:func:`ppbook.replanner.open_beams`); in
  the front ±90° (bubble halved when the full one closes every beam) the best point is the free beam nearest the bearing of the first clear
  waypoint past the obstruction (on the side the first step chose, while that side has one);
  a segment of at most ``mode2_segment_length`` / 2 is appended
  toward it, at a speed scaled by the gap's depth (``speed_replan`` from ``detect_distance``
  deep, half of it at one step);
* when the straight leg to the first clear waypoint past the obstruction is free by
  ``clearance``, it is appended (mode 3, ``return_index``) and on reaching it the robot
  follows the original path again (``rejoined``).

Stops: ``goal_blocked`` (the goal is covered), ``no_opening`` (no gap), ``no_return_point``
(``4 · max_mode2_segments`` steps without rejoining); with a map, the last two re-plan first
(the modes' recovery, :attr:`ppbook.replanner.ReplannerParams.recovery`).
"""

from __future__ import annotations

import math

import numpy as np

from .replanner import KNOWN, Replanner, _segment_clearance, open_beams

#: the slowest gap-following speed, as a fraction of ``speed_replan``
MIN_SPEED_SCALE = 0.5


class FollowGap(Replanner):
    """Follow-the-Gap on the path (module docstring); parameters as :class:`Replanner`."""

    uses_openings = False             # its best point is not the widest opening's middle

    def __init__(self, path, params, **kwargs):
        super().__init__(path, params, **kwargs)
        self.step_length = 0.5 * self.p.mode2_segment_length
        self.max_steps = 4 * self.p.max_mode2_segments
        self.steps = 0
        self.speed_scale = None

    def _update(self, **kw):
        upd = super()._update(**kw)
        upd.speed_scale = self.speed_scale if self.mode == 1 else None
        return upd

    def _decide(self, t, pose, ranges, labels):
        """Detect, step through the gap, rejoin, for one tick (module docstring)."""
        x, y, _ = pose
        self._tick = (pose, ranges, labels)
        if self.mode == 0:
            self._advance_progress(x, y)
            seen, covered = self._sense(ranges, pose, labels)
            if seen is None or seen[0] > self.p.detect_distance:
                return self._update()
            if covered:
                return self._stop(t, "goal_blocked", "an obstacle covers the goal")
            rng, obstruction, j = seen
            self.cut, self.steps = j, 0
            self.record(t, "sighted", x=obstruction[0], y=obstruction[1],
                        detail=f"range {rng:.2f} m, waypoint {j}")
            return self._gap_step(t, pose, ranges)
        L = self._lookahead() or self.lookahead
        if not self._reached(pose, self.wp2, L):
            return self._update()
        if self.mode == 3:
            self.mode = 0
            self.progress = self.return_index
            self.sighted = KNOWN
            self.avoided += 1
            self.record(t, "rejoined", x=self.wp2[0], y=self.wp2[1])
            return self._update(follow=(self.offset + self.return_index, self.offset + self.last))
        return self._gap_step(t, pose, ranges)

    def _gap_step(self, t, pose, ranges):
        x, y, yaw = pose
        p = self.p
        here = np.array([x, y])
        points, _, _ = self._points(ranges, pose)
        clear = self._clear_after(points)
        if not clear.any():
            return self._stop(t, "goal_blocked", "no waypoint past the obstruction is clear of it")
        past = self._past(points)
        first = past + int(np.argmax(clear))
        # rejoin: a clear straight leg to the first clear waypoint past the obstruction
        target = self.path[first]
        if (math.dist(here, target) <= p.detect_distance + p.clearance
                and _segment_clearance(here, target, points) >= p.clearance):
            self.return_index = first
            self.wp1, self.wp2 = here, target.copy()
            self.mode = 3
            self.record(t, "mode3", x=target[0], y=target[1], return_index=first)
            return self._new_span(here, self.wp2)
        self.steps += 1
        if self.steps > self.max_steps:
            return self._stop(t, "no_return_point", f"{self.max_steps} gap steps without rejoining")
        beam, depth = self._best_beam(ranges, pose, target, p.clearance)
        if beam is None:                   # close to the obstacle: a bubble the robot just fits
            beam, depth = self._best_beam(ranges, pose, target, 0.5 * p.clearance)
        if beam is None:
            return self._stop(t, "no_opening", "no gap in the front half of the scan")
        heading = yaw + float(self.angles[beam])
        reading = float(ranges[beam]) if np.isfinite(ranges[beam]) else self.range_max
        length = min(self.step_length, max(reading - p.clearance, 0.05))
        self.wp1, self.wp2 = here, here + length * np.array([math.cos(heading), math.sin(heading)])
        self.speed_scale = float(np.clip(depth / p.detect_distance, MIN_SPEED_SCALE, 1.0))
        self.mode = 1
        self.record(t, "mode1", angle_deg=math.degrees(float(self.angles[beam])),
                    x=self.wp2[0], y=self.wp2[1], window_center_deg=0.0, window_half_deg=90.0,
                    detail=f"gap step {self.steps}, depth {depth:.2f} m")
        return self._new_span(here, self.wp2)

    def _best_beam(self, ranges, pose, target, clearance):
        """(beam index, gap depth [m]) of the best point: in the front ±90°, after the nearest
        point's bubble (``clearance`` [m] + half the robot's width), the free beam nearest the
        bearing of ``target``; (None, 0) if none."""
        r = np.asarray(ranges, dtype=float)
        front = np.flatnonzero(self.front)
        front = front[np.argsort(self.angles[front])]          # right to left, across 0°
        rf, af = r[front], self.angles[front]
        free = open_beams(rf, af, self.step_length + clearance, clearance)
        finite = np.isfinite(rf)
        if finite.any():                               # the nearest point's safety bubble
            k = int(np.argmin(np.where(finite, rf, np.inf)))
            bubble = clearance + self.half_width
            rz = np.where(finite, rf, 0.0)
            near = np.hypot(rz * np.cos(af) - rf[k] * math.cos(af[k]),
                            rz * np.sin(af) - rf[k] * math.sin(af[k]))
            if rf[k] > bubble:
                half = math.asin(min(1.0, bubble / rf[k]))
                free &= np.abs(af - af[k]) > half
            free &= ~(finite & (near <= bubble))
        if not free.any():
            return None, 0.0
        x, y, yaw = pose
        bearing = math.atan2(target[1] - y, target[0] - x) - yaw
        signed = (af - bearing + math.pi) % (2 * math.pi) - math.pi
        off = np.abs(signed)
        if self.steps > 1:                 # keep to the side the first step chose
            same = free & (signed * self.side >= 0)
            free = same if same.any() else free
        k = int(np.argmin(np.where(free, off, np.inf)))
        if self.steps == 1:
            self.side = 1 if signed[k] >= 0 else -1
        # the gap holding it: its depth is the smallest reading over the gap (capped at range)
        edges = np.flatnonzero(np.diff(np.concatenate([[0], free.view(np.int8), [0]])))
        starts, ends = edges[::2], edges[1::2]
        g = int(np.flatnonzero((starts <= k) & (k < ends))[0])
        depth = float(np.min(np.where(np.isfinite(rf[starts[g]:ends[g]]),
                                      rf[starts[g]:ends[g]], self.range_max)))
        return int(front[k]), depth


__all__ = ["FollowGap", "MIN_SPEED_SCALE"]
