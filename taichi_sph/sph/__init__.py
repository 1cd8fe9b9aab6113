"""The WCSPH scheme of the paper's section 2, in Taichi: one file per term or part.

Nothing here reads case files, writes run directories, analyses or draws; ``solver.Solver``
takes a ``case.geometry.Setup`` and the numerics of a case and advances the particles.
Importing this package imports no Taichi: ``kinds`` and ``kernel_numpy`` are plain Python,
for the layers above that must not depend on Taichi.
"""
