"""Talos (PAL Robotics) from example-robot-data: a shorthand for ``load_robot("talos")``.

Everything about Talos is in its description, `robots/descriptions/talos.yaml`.
"""

from __future__ import annotations


def load_talos(with_visuals: bool = False):
    """Talos as a `mcwcm.robots.Robot` (`robots.load_robot`, cached)."""
    from .robots import load_robot

    return load_robot("talos", with_visuals=with_visuals)
