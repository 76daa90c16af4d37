"""Analyses built on the engine: responses, static loads, forcing checks,
excitation, base motion, random vibration and flexible foundations."""
