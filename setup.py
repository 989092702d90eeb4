"""Build the compiled parts (metadata lives in pyproject.toml): the small SOCP interior-point solver.

Only a C compiler and the Python headers are needed (no NumPy headers: the extension reads arrays
through the buffer protocol).
"""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension(
            "graspopt._socp_c._ipm",
            sources=[
                "graspopt/_socp_c/ipm.c",
                "graspopt/_socp_c/kkt.c",
                "graspopt/_socp_c/module.c",
                "graspopt/_socp_c/values.c",
            ],
            depends=["graspopt/_socp_c/ipm.h", "graspopt/_socp_c/values.h"],
            extra_compile_args=["-O3", "-std=c99", "-fno-math-errno"],
        ),
        # the slip analysis' event crossings (graspopt.planning.stu_events): bit-identical to the Python forms
        Extension(
            "graspopt._socp_c._slip",
            sources=["graspopt/_socp_c/slip_events.c"],
            extra_compile_args=["-O3", "-std=c99", "-fno-math-errno"],
        ),
        # the STU hold's residual evaluation (graspopt.mechanics.stu.hold): the NumPy glue after the kinematics
        Extension(
            "graspopt._socp_c._hold",
            sources=["graspopt/_socp_c/hold_kernels.c"],
            depends=["graspopt/_socp_c/buf.h"],
            extra_compile_args=["-O3", "-std=c99", "-fno-math-errno"],
        ),
        # the STU closing's step (graspopt.mechanics.stu.closing_energy): the active-set box QP of each Newton step
        Extension(
            "graspopt._socp_c._closing",
            sources=["graspopt/_socp_c/closing_kernels.c"],
            depends=["graspopt/_socp_c/buf.h"],
            extra_compile_args=["-O3", "-std=c99", "-fno-math-errno"],
        ),
        # the STU skin's rows in the statics matrix (graspopt.mechanics.stu.body_statics): the chain's suffix sums
        Extension(
            "graspopt._socp_c._body",
            sources=["graspopt/_socp_c/body_kernels.c"],
            depends=["graspopt/_socp_c/buf.h"],
            extra_compile_args=["-O3", "-std=c99", "-fno-math-errno"],
        ),
    ]
)
