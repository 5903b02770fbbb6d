"""The learners and one training run: actor, critics (and the variant registry they serve), SAC, replay,
seeding, ``model.pt`` and the run that writes episodes.csv/eval.csv. Imports ``world`` and below; uses torch.
"""
