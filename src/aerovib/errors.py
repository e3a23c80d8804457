"""The exceptions aerovib raises.

``AerovibError`` is the root. Bad input is a :class:`ModelError`, which is also a
``ValueError`` (as scipy raises for bad arguments); a problem that has no solution or does
not converge is an :class:`AnalysisError`, also a ``RuntimeError``; an output folder that
cannot be written is an :class:`OutputError`.

A :class:`ModelError` carries every problem found, each with the key it concerns and the rule
broken, so that a model file with three mistakes is reported once with all three::

    beam.toml: [system].mass: must be positive (got -1 kg)
    beam.toml: [analysis.0].duraton: unknown key (did you mean 'duration'?)
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["AerovibError", "AnalysisError", "ModelError", "OutputError", "Problem"]


class AerovibError(Exception):
    """Root of every exception aerovib raises on purpose."""


@dataclass(frozen=True)
class Problem:
    """One broken rule: where (``key``, e.g. ``"[system].mass"``) and what (``message``)."""

    key: str
    message: str

    def __str__(self) -> str:
        return f"{self.key}: {self.message}" if self.key else self.message


class ModelError(ValueError, AerovibError):
    """Invalid input: a model file, a key, a value or a unit.

    Parameters
    ----------
    problems : str or list of Problem
        The problems found; a plain string is one problem with no key.
    file : str, optional
        The model file the problems were found in; it prefixes every line.
    """

    def __init__(self, problems: str | Problem | list[Problem], file: str | None = None):
        if isinstance(problems, str):
            problems = [Problem("", problems)]
        elif isinstance(problems, Problem):
            problems = [problems]
        self.problems: list[Problem] = list(problems)
        self.file = file
        super().__init__(str(self))

    def __str__(self) -> str:
        prefix = f"{self.file}: " if self.file else ""
        return "\n".join(f"{prefix}{p}" for p in self.problems)

    def within(self, section: str = "", file: str | None = None) -> ModelError:
        """The same problems with their keys placed under ``section`` and the file named."""
        problems = [Problem(_join_key(section, p.key), p.message) for p in self.problems]
        return ModelError(problems, file=file or self.file)


class AnalysisError(RuntimeError, AerovibError):
    """An analysis that could not produce an answer (no convergence, no solution)."""


def _join_key(section: str, key: str) -> str:
    if not section:
        return key
    if not key:
        return section
    return f"{section}{key}" if key.startswith("[") else f"{section}.{key}"


class OutputError(AerovibError):
    """An output folder that cannot be written: one line, naming it and the reason.

    ``exit_code`` is 2 when the place given is wrong (a file where the folder goes, the
    working folder itself) and 1 when the machine refuses (a full disk, no permission).
    """

    def __init__(self, message: str, exit_code: int = 1) -> None:
        super().__init__(message)
        self.exit_code = exit_code
