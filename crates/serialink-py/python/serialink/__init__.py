"""serialink: kinematics and dynamics of serial robot arms on numpy arrays.

>>> import numpy as np, serialink as sl
>>> robot = sl.Robot.load("puma560")
>>> robot.rnea(np.zeros(6), np.zeros(6), np.zeros(6)).shape
(6,)

Every array method takes one state, shape (n,), or N states, shape (N, n) (one per row),
and returns arrays whose leading dimension mirrors the input's. Batches run on the Rust batch
kernels with the GIL released. Bad input raises ``ValueError`` (``TypeError`` for a
non-numeric dtype) with the Rust message; robot files that cannot be read raise
``serialink.ModelError``, a ``ValueError``. ``serialink.ray`` spreads a batch over a Ray
cluster (needs ``ray``); ``python -m serialink`` runs the command line's demo.

Batches run on one thread per core (or ``RAYON_NUM_THREADS``); ``set_num_threads(k)`` gives
them k threads of their own (``None``: back to the default), ``num_threads()`` says how many
they use now.
"""

from ._serialink import IkResult, ModelError, Robot, __version__, builtin_names, num_threads, set_num_threads

__all__ = ["IkResult", "ModelError", "Robot", "__version__", "builtin_names", "num_threads", "set_num_threads"]
