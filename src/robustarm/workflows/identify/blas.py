"""One BLAS thread for identification's linear algebra.

Everything identification factors or multiplies is small or thin: p ≤ ~100 columns (the Panda:
91), the trust-region fit's SVD of a 2p × p Jacobian hundreds of times, the excitation
design's p × p Gram matrices thousands of times, one QR of the tall stacked regressor. With
OpenBLAS's default of one thread per core, each of these small calls wakes and joins a team
of threads; on cores shared with other work a descheduled team member stalls the call, and
on 2 busy cores an SVD of 182 × 91 measured 55–200 ms instead of 7 ms with one thread
(docs/identification.md, "Speed"). The tall QR, the one large product, was not faster with
two threads there either. So identification runs with one BLAS thread, restored afterwards,
whatever the environment sets; the user need not set OPENBLAS_NUM_THREADS.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """Limit every loaded BLAS library (OpenBLAS, MKL, BLIS) to one thread inside the block.

    Used as a decorator (``@one_blas_thread()``) on the entry points; nested uses are cheap.
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # an environment installed before the dependency: slower, not wrong
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield
