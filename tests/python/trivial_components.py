"""Python components for the tests: a constant-command controller and an estimator that passes
the GPS fix on; imported by the tests and, by file, by a batch's children."""

import fieldtrack


class Constant:
    def __init__(self, scenario, context):
        self.u1 = scenario["reference.speed_mps"] if "reference.speed_mps" in scenario else 1.0
        self.prepared = 0

    def feedback(self, estimate, t_s):
        return fieldtrack.Command(1.0, 0.0)

    def prepare(self, t_next_s):
        self.prepared += 1


class GpsOnly:
    def __init__(self, scenario, context):
        self.d = context.antenna_offset_m

    def estimate(self, y):
        return fieldtrack.Estimate(x_m=y.gps_x_m, y_m=y.gps_y_m, delta_rad=y.delta_rad,
                                   u1_hat_mps=y.u1_mps)


fieldtrack.register_controller("test_constant", Constant, "constant command (tests)")
fieldtrack.register_estimator("test_gps_only", GpsOnly, "GPS fix as the estimate (tests)")
