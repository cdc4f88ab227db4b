from ._serialink import ModelError as ModelError
from ._serialink import Robot as Robot
from ._serialink import __version__ as __version__
from ._serialink import builtin_names as builtin_names

__all__ = ["ModelError", "Robot", "__version__", "builtin_names"]
