"""The Rust side of the package (see ``bernstein``): options as the command line's."""

from typing import Any, Callable, Dict, List, Optional, Tuple

def run(
    argv: List[str], series: str, progress: Optional[Callable[[float], Any]] = None
) -> Dict[str, Any]:
    """A learning run: ``doc``, the JSON of ``bernstein run --json``, and ``arrays``, a
    dict of numpy arrays."""

def experiment(
    key: str, argv: List[str], progress: Optional[Callable[[float], Any]] = None
) -> Dict[str, Any]:
    """An experiment of the registry: ``doc`` (its JSON), ``summary``, ``notes``,
    ``failure`` and ``series`` (a list of (name, unit, numpy array))."""

def presets() -> List[str]:
    """The built-in presets' names."""

def experiments() -> List[Tuple[str, str, str]]:
    """The experiments of the registry: (key, label, blurb)."""

def options(key: str) -> List[str]:
    """The long options of the command ``key`` (``run`` or an experiment's)."""

def fields(key: str, preset: Optional[str] = None, config: Optional[str] = None) -> List[str]:
    """The dotted paths of the preset's fields that ``--set FIELD=VALUE`` sets."""

def units(key: str, argv: List[str]) -> Optional[List[str]]:
    """The units of work of ``key`` with ``argv`` that ``--shard K/N`` shares out, by name
    (unit i is in share K of N when i mod N = K − 1), the settings checked; ``None``: not
    shared out."""

def merge(key: str, docs: List[str]) -> Dict[str, Any]:
    """Joins the JSON documents of the shares of one call of ``key`` (``sweep``,
    ``compare``): ``doc``, ``summary``, ``notes``, ``failure``, ``series`` and
    ``complete``."""
