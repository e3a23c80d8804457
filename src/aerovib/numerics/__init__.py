"""Numerical kernels that see arrays, never files or model-file keys.

:mod:`~aerovib.numerics.eigen` solves the symmetric pencils of every structural model (dense,
sparse shift-invert, rigid modes, refined eigenpairs); :mod:`~aerovib.numerics.discretize`
integrates linear time response exactly (first- and second-order hold, block-diagonal modal
form). They import only :mod:`aerovib.errors`; every physics package builds on them.
"""
