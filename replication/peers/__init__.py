"""Peer learners: other people's implementations run on the project's env, budget and held-out set."""
