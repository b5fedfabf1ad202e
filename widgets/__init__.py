"""Anima Sandbox views: ipywidgets controls, pythreejs scenes and matplotlib figures.

Widgets call the core (``sandbox``) and convert at the boundary; they hold no algorithm.
Every view is built from the kit in :mod:`widgets.base`; the views themselves are the flat
modules here, one per chapter theme (``widgets.gimbal``, ``widgets.flock_views`` ...).
three.js stores quaternions scalar-last ``(x, y, z, w)``; the conversion from the core's
scalar-first order happens in ``widgets.base.convert`` and nowhere else.
"""
