from ._serialink import IkResult as IkResult
from ._serialink import ModelError as ModelError
from ._serialink import Robot as Robot
from ._serialink import __version__ as __version__
from ._serialink import builtin_names as builtin_names
from ._serialink import num_threads as num_threads
from ._serialink import set_num_threads as set_num_threads

__all__ = ["IkResult", "ModelError", "Robot", "__version__", "builtin_names", "num_threads", "set_num_threads"]
