"""Running a case: the Taichi backend, the pre-flight report, the time loop with its health
checks, checkpoints and progress, writing the run directory as it goes."""
