"""Read a committed file as it was at a git revision (``git show REV:path``), or from a folder standing for one."""

from __future__ import annotations

import subprocess
from pathlib import Path

from replication.errors import RunFileError


class Tree:
    """One side of a comparison: a git revision of the repository at ``root``, or a plain folder."""

    def __init__(self, where: str, root: Path | str = "."):
        self.root = Path(root)
        self.folder = Path(where) if Path(where).is_dir() else None
        self.revision = None if self.folder is not None else self._resolve(where)
        self.name = str(self.folder) if self.folder is not None else f"{where} ({self.revision[:12]})"

    def _resolve(self, revision: str) -> str:
        try:
            result = subprocess.run(
                ["git", "rev-parse", "--verify", "--quiet", f"{revision}^{{commit}}"],
                cwd=self.root,
                capture_output=True,
                text=True,
            )
        except OSError:  # no git on this machine
            result = None
        if result is None or result.returncode != 0:
            raise RunFileError(f"{revision}: neither a folder nor a git revision of {self.root.resolve()}")
        return result.stdout.strip()

    def files(self, under: str) -> list[str]:
        """Every file's path (relative to the repository or folder) below ``under``, sorted."""
        if self.folder is not None:
            base = self.folder / under
            return sorted(p.relative_to(self.folder).as_posix() for p in base.rglob("*") if p.is_file())
        result = subprocess.run(
            ["git", "ls-tree", "-r", "--name-only", self.revision, "--", under],
            cwd=self.root,
            capture_output=True,
            text=True,
            check=True,
        )
        return sorted(result.stdout.splitlines())

    def read_bytes(self, path: str) -> bytes | None:
        """The file's bytes on this side, or None where it has no such file."""
        if self.folder is not None:
            file = self.folder / path
            return file.read_bytes() if file.is_file() else None
        result = subprocess.run(["git", "show", f"{self.revision}:{path}"], cwd=self.root, capture_output=True)
        return result.stdout if result.returncode == 0 else None

    def read(self, path: str) -> str | None:
        """The file's text on this side, or None where it has no such file."""
        data = self.read_bytes(path)
        return None if data is None else data.decode()
