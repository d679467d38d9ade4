"""Vessels in motion: kinematics, guidance along timed grid plans, the online simulator."""
