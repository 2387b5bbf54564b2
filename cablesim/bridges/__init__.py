"""Bridges from a MuJoCo robot to the analytic model of the same robot: parameters and plant."""
