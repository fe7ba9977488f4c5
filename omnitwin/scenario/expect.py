"""The metrics an [expect] table may bound: the run loop's metrics file has exactly these keys."""

RUN_METRICS = (
    "sim_time_s",
    "wall_time_s",
    "real_time_factor",
    "min_clearance_m",
    "collisions",
    "warnings",
    "diverged",
)
PACKAGE_METRICS = (
    "convergence_time_s",
    "max_error_after_convergence_m",
    "rms_error_m",
    "rms_error_after_settle_m",
    "final_error_m",
    "path_rms_error_m",
    "final_path_error_m",
    "max_path_error_after_settle_m",
    "yaw_drift_rad",
    "max_slip_m_per_s",
    "time_without_wheels_s",
)
