"""The world of the paper (§3.1-3.2): the Gymnasium env, its reward terms, a PettingZoo view and wrappers.

Imports nothing of the package but ``config``-level modules; the learners and everything above import it.
"""
