"""The numeric profile: which CPU code paths numpy, ATen and MKL take, pinned before either library loads.

numpy, PyTorch's ATen and MKL each pick kernels by the CPU they find (AVX-512 or AVX2, Intel or AMD), and a 1-ulp
difference grows through training into other runs. The profile's variables, set before numpy or torch is
imported (``replication/__init__.py`` applies it first), make every x86-64 CPU with AVX2 take the same paths.
``REPLICATION_NUMERIC_PROFILE`` names it:

- ``avx2`` (default): MKL's AVX2 branch in its reproducible mode, ATen's AVX2 kernels, numpy without its AVX-512
  kernels. What each setting does to this project's bytes was measured (docs/numeric_profile.md).
- ``compatible``: the same with MKL's vendor-neutral SSE2 branch, the one MKL documents as reproducible on non-Intel
  CPUs; its SAC update is 2.2-2.6x slower.
- ``native``: nothing pinned, for exploratory work; every provenance.json says ``exploratory``.

A variable the environment already holds at the profile's value is respected; one at another value stops every
command (``require``), naming it. ``OPENBLAS_CORETYPE``, which some sites set for correctness, is never set or
refused here, only recorded.
"""

from __future__ import annotations

import os
import sys

from replication.errors import ProfileError

PROFILE_VARIABLE = "REPLICATION_NUMERIC_PROFILE"
DEFAULT = "avx2"
_PINNED = {
    "ATEN_CPU_CAPABILITY": "avx2",  # ATen's vectorised kernels (exp, tanh, softmax, reductions): AVX-512 otherwise
    "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR",  # numpy's float64 sin/cos/exp: SVML on AVX-512
}
PROFILES: dict[str, dict[str, str]] = {
    "avx2": {"MKL_CBWR": "AVX2", **_PINNED},
    "compatible": {"MKL_CBWR": "COMPATIBLE", **_PINNED},
    "native": {},
}
RECORDED = ("OPENBLAS_CORETYPE",)  # a site's own setting: kept as it is and written to provenance
LIBRARIES = ("numpy", "torch")  # each reads its variables once, when it loads


def _state() -> dict:
    """Apply the profile named in the environment to ``os.environ``; what it set and what stops it."""
    name = os.environ.get(PROFILE_VARIABLE, DEFAULT)
    if name not in PROFILES:
        return {"name": name, "problems": [f"{PROFILE_VARIABLE}: got {name!r}, expected one of {sorted(PROFILES)}"]}
    loaded = [lib for lib in LIBRARIES if lib in sys.modules]
    problems, source = [], {}
    for variable, value in PROFILES[name].items():
        held = os.environ.get(variable)
        if held is None:
            os.environ[variable] = value
            source[variable] = "profile"
            problems += [
                f"{variable}: {lib} was imported before the numeric profile could set it; import replication first, "
                f"or export {variable}={value!r} before starting Python"
                for lib in loaded
            ]
        elif held == value:
            source[variable] = "environment"
        else:
            problems.append(
                f"{variable}: the environment sets {held!r}, numeric profile {name!r} pins {value!r}; unset it, or "
                f"set {PROFILE_VARIABLE}=native for exploratory work"
            )
    return {"name": name, "source": source, "problems": problems}


_STATE = _state()


def problems() -> list[str]:
    """Why the profile is not in effect, one line each naming its variable; empty when it is."""
    return list(_STATE["problems"])


def require() -> None:
    """Raise ProfileError (one line per problem, each naming its variable) unless the profile is in effect."""
    problems = _STATE["problems"]
    if len(problems) == 1:
        raise ProfileError(f"numeric profile not in effect: {problems[0]}")
    if problems:
        raise ProfileError("numeric profile not in effect:\n  " + "\n  ".join(problems))


def in_effect() -> dict:
    """The profile as provenance.json records it: its name, each pinned variable's value, the site's own settings."""
    name = _STATE["name"]
    record = {
        "name": name,
        "variables": {v: os.environ.get(v) for v in PROFILES.get(name, {})},
        **({"exploratory": True} if name == "native" else {}),
    }
    site = {v: os.environ[v] for v in RECORDED if v in os.environ}
    if site:
        record["site"] = site
    return record
