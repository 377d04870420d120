"""Refinement: plans, the numpy reference backend, the fused Rust kernel, matrices and
stencil tables. Needs only :mod:`subdiv.core`.
"""
