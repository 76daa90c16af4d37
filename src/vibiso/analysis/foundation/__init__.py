"""Flexible foundations: receptance models, coupling and insertion loss."""
