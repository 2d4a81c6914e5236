"""fuzzynav: fuzzy-logic navigation and trajectory tracking for omnidirectional platforms.

The public surface is what ``__all__`` lists; everything else is private and may change.
"""

from __future__ import annotations

from fuzzynav.errors import (
    BoardCapacityError,
    FuzzyNavError,
    InferenceInputError,
    InputFileError,
    ParameterError,
    PathFileError,
    Problem,
    RuleBaseError,
    WorldError,
)

__version__ = "0.1.0"

__all__ = [
    "BoardCapacityError",
    "FuzzyNavError",
    "InferenceInputError",
    "InputFileError",
    "ParameterError",
    "PathFileError",
    "Problem",
    "RuleBaseError",
    "WorldError",
    "__version__",
]
