"""A controller of your own for omnitwin: feed-forward plus proportional tracking, with yaw hold.

Run it on either engine:

    omnitwin run scenarios/paper/fstc_case1.toml --engine ideal --controller examples/follow_reference.py:FollowReference
"""

import numpy as np

from omnitwin import ControllerInfo, Observation, PackageCommands


class FollowReference:
    """u_c = (B'(t) + k_p e) / k_v per package, scaled into the drive's voltage limit; yaw held."""

    def __init__(self, gain_per_s: float = 2.0, yaw_gain_per_s: float = 2.0) -> None:
        self.gain_per_s, self.yaw_gain_per_s = gain_per_s, yaw_gain_per_s

    def reset(self, info: ControllerInfo) -> None:
        self.k_v = info.rim_speed_per_volt_m_per_s  # no-load rim speed per volt [m/s/V]
        self.cap_v = info.limits.max_voltage_v or np.inf  # 0 means no limit
        self.start_yaw = None

    def __call__(self, obs: Observation) -> PackageCommands:
        if self.start_yaw is None:
            self.start_yaw = obs.poses[..., 2].copy()  # (B, n): hold the yaw the run starts with
        error = obs.reference_xy - obs.poses[..., :2]  # (B, n, 2) [m]
        u = (obs.reference_velocity_xy + self.gain_per_s * error) / self.k_v  # [V]
        u *= np.minimum(1.0, self.cap_v / np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), 1e-12))
        yaw_error = np.angle(np.exp(1j * (self.start_yaw - obs.poses[..., 2])))  # wrapped [rad]
        return PackageCommands(np.concatenate([u, (self.yaw_gain_per_s * yaw_error / self.k_v)[..., None]], axis=-1))
