"""The one error type of user-facing failures, and its kinds.

Anything a user can fix (a config value, a run file, a checkpoint, a model file, the claims file, the paper
spec) raises a :class:`ReplicationError`; ``cli.main`` catches it once, prints ``error: <message>`` and exits
with status 2. The subclasses say which input is at fault, for callers that want to tell them apart.
Programming errors (a wrong shape passed to ``env.step``, a step after the episode ended) stay plain
``ValueError``/``RuntimeError``: they are bugs in the caller, not inputs to fix.
"""


class ReplicationError(Exception):
    """A failure the user can fix; its message names the file or key, the value and what was expected."""


class ConfigError(ReplicationError):
    """A configuration file is unreadable or its merged content breaks the schema (or a rule beside it)."""


class SpecError(ConfigError):
    """The paper spec (``paper/spec.yaml``) is missing, unreadable or malformed."""


class ProfileError(ReplicationError):
    """The numeric profile cannot be in effect: an unknown name, a variable set otherwise, a library loaded early."""


class SpecMismatch(ReplicationError):
    """Paper values that the config, or the env built from it, does not carry."""


class CheckEnvError(ReplicationError):
    """gymnasium's ``check_env`` rejected the environment."""


class RunFileError(ReplicationError):
    """A run file (episodes.csv, eval.csv, provenance.json) or an aggregated table is missing or breaks its contract."""


class CheckpointError(ReplicationError):
    """A checkpoint is unreadable or belongs to another run."""


class NonFiniteLoss(ReplicationError):
    """A loss or Q value became NaN or infinite: training diverged."""


class ModelError(ReplicationError):
    """A model file is missing, unreadable or does not fit what the caller needs."""


class RecordError(ReplicationError):
    """A run cannot be recorded or plotted with the given config and options."""


class ClaimsError(ReplicationError):
    """The claims file is unreadable or a claim in it is malformed."""
