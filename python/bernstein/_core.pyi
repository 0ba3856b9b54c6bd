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
