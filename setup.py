"""Build of the optional C kernel; everything else is declared in pyproject.toml.

``mocapfda.rfda._kernels`` computes smooth_basis's coefficients and per-curve
sums of squares from one read of the data, and pca_fd's moments without a
shifted copy of the coefficients (see ``mocapfda/rfda/_kernels.c``).
It is ``optional``: where no C compiler is available the build goes on without
it, and mocapfda uses its numpy path, which gives the same results to rounding.
"""

import os

from setuptools import Extension, setup

# GCC and Clang take -O3; MSVC spells it /O2 and warns about options it does not know
args = ["/O2"] if os.name == "nt" else ["-O3"]

setup(
    ext_modules=[
        Extension("mocapfda.rfda._kernels", ["mocapfda/rfda/_kernels.c"], extra_compile_args=args, optional=True)
    ]
)
