"""Checks of the world and the learners against the paper and the machine: validate-env and bench."""
