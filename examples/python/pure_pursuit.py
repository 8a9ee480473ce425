"""A pure-pursuit path tracker written in Python, registered as the controller `py_pure_pursuit`.

Geometry (rear axle, the model of Kraus et al. 2013, Eq. 1): the goal is the point of the path a
lookahead distance L = L0 + k_v v beyond the nearest point to the estimated rear axle. The arc
through the rear axle, tangent to the heading, that reaches the goal at distance D under the angle
alpha (goal direction minus heading) has curvature c = 2 sin(alpha) / D. The model turns with
curvature tan(mu delta) / l, so the steering angle that drives that arc is
delta* = atan(c l) / mu, clamped to the steering limit; the steering rate closes a proportional
loop on it, u2 = k_delta (delta* - delta_hat), clamped to the rate limit. The wheel speed follows
the time-based reference: u1 = (v_ref(t) + k_s e_lag) / kappa, where e_lag is how far the rear
axle lags behind the reference point of time t along the path's tangent.

It reads its gains from the scenario's tracker.* keys, the limits from nmpc.*, and kappa, mu from
the estimate (1 with nmpc.fixed_params), so it is compared with the built-in pure_pursuit on the
same settings.
"""

import math

import numpy as np

import fieldtrack


class PurePursuit:
    """State: the progress index along the reference polyline (searches stay near it, so a path
    may cross itself)."""

    def __init__(self, scenario, context):
        ref = context.reference
        self.x, self.y, self.s = ref["x_m"], ref["y_m"], ref["s_m"]
        self.t, self.speed = ref["t_s"], ref["speed_mps"]
        self.wheelbase_m = context.wheelbase_m
        self.fixed = context.fixed_params or scenario["nmpc.fixed_params"]
        self.lookahead_m = scenario["tracker.lookahead_m"]
        self.lookahead_gain_s = scenario["tracker.lookahead_gain_s"]
        self.steer_gain_1ps = scenario["tracker.steer_gain_1ps"]
        self.progress_gain_1ps = scenario["tracker.progress_gain_1ps"]
        self.delta_max = math.radians(scenario["nmpc.steer_angle_max_deg"])
        self.rate_max = math.radians(scenario["nmpc.steer_rate_max_degps"])
        self.speed_max = scenario["nmpc.speed_max_mps"]
        self.index = 0
        self.window = max(1, int(10.0 / max(self.s[1] - self.s[0], 1e-3)))  # 10 m of path

    def _nearest(self, px, py):
        lo, hi = max(0, self.index - self.window), min(len(self.x), self.index + self.window)
        d2 = (self.x[lo:hi] - px) ** 2 + (self.y[lo:hi] - py) ** 2
        self.index = lo + int(np.argmin(d2))
        return self.index

    def feedback(self, estimate, t_s):
        kappa = 1.0 if self.fixed else max(estimate.kappa, 0.05)
        mu = 1.0 if self.fixed else max(estimate.mu, 0.05)
        px, py, heading = estimate.x_m, estimate.y_m, estimate.heading_rad

        # Speed: the reference speed at t plus the lag along the reference's tangent at t.
        k = min(int(np.searchsorted(self.t, t_s)), len(self.t) - 1)
        v_ref = self.speed[k]
        if k + 1 < len(self.x):
            tx, ty = self.x[k + 1] - self.x[k], self.y[k + 1] - self.y[k]
            norm = math.hypot(tx, ty) or 1.0
            lag = ((self.x[k] - px) * tx + (self.y[k] - py) * ty) / norm
        else:
            lag = 0.0
        ground_speed = min(max(v_ref + self.progress_gain_1ps * lag, 0.0), self.speed_max * kappa)
        u1 = min(ground_speed / kappa, self.speed_max)

        # Steering: the arc to the lookahead point.
        i = self._nearest(px, py)
        lookahead = self.lookahead_m + self.lookahead_gain_s * abs(estimate.u1_hat_mps * kappa)
        j = min(int(np.searchsorted(self.s, self.s[i] + lookahead)), len(self.s) - 1)
        gx, gy = self.x[j] - px, self.y[j] - py
        distance = math.hypot(gx, gy)
        if distance < 1e-6:
            curvature = 0.0
        else:
            alpha = math.atan2(gy, gx) - heading
            curvature = 2.0 * math.sin(alpha) / distance
        delta_goal = math.atan(curvature * self.wheelbase_m) / mu
        delta_goal = min(max(delta_goal, -self.delta_max), self.delta_max)
        u2 = self.steer_gain_1ps * (delta_goal - estimate.delta_rad)
        u2 = min(max(u2, -self.rate_max), self.rate_max)
        return u1, u2


fieldtrack.register_controller(
    "py_pure_pursuit", PurePursuit, "pure pursuit in Python (examples/python/pure_pursuit.py)")
