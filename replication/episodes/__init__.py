"""Episodes of a trained policy: traces of evaluation episodes, rerun recordings and episode figures.
Imports ``learn`` (to load and roll the model) and ``world``.
"""
