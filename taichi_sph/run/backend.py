"""Starting Taichi on the backend the user asked for, without the crashes of this machine:
``ti.gpu``, ``ti.opengl`` and ``ti.gles`` segfault inside the availability check where there
is no GPU (docs/taichi.md), so 'gpu' tries CUDA, then Vulkan, and reports which it got;
an arch that is not available is an error, not a silent fall-back to the CPU."""

import os

ARCHES = ("cpu", "gpu", "cuda", "vulkan")
_started: str | None = None  # the arch this process's Taichi runs on, once started
_threads: int | None = None  # the CPU threads it was started with (None: every core)


class BackendError(RuntimeError):
    pass


def init_taichi(arch: str = "cpu", threads: int | None = None, precision: str = "f32",
                quiet: bool = True) -> str:
    """ti.init on the chosen arch; returns the name of the arch Taichi runs on."""
    global _started, _threads
    _started, _threads = _init(arch, threads, precision, quiet), threads
    return _started


def started() -> tuple[str | None, int | None]:
    """The arch this process's Taichi runs on and the CPU threads it was started with."""
    return _started, _threads


def ensure_taichi(arch: str = "cpu", threads: int | None = None,
                  precision: str = "f32") -> str:
    """Start Taichi unless this process already has (scripts and notebooks that run several
    cases start it once); returns the arch it runs on."""
    return _started or init_taichi(arch, threads, precision)


def _init(arch, threads, precision, quiet) -> str:
    os.environ.setdefault("TI_SKIP_VERSION_CHECK", "ON")
    import taichi as ti

    fp = ti.f32 if precision == "f32" else ti.f64
    kwargs = {"default_fp": fp, "log_level": ti.WARN if quiet else ti.INFO,
              "random_seed": 0}
    if threads:
        kwargs["cpu_max_num_threads"] = threads
    if arch == "cpu":
        ti.init(arch=ti.cpu, **kwargs)
        return "x64" if ti.lang.impl.current_cfg().arch == ti.x64 else str(
            ti.lang.impl.current_cfg().arch)
    tries = {"gpu": ("cuda", "vulkan"), "cuda": ("cuda",), "vulkan": ("vulkan",)}[arch]
    for name in tries:
        ti.init(arch=getattr(ti, name), **kwargs)
        if ti.lang.impl.current_cfg().arch == getattr(ti, name):
            return name
    raise BackendError(f"--arch {arch}: no {' or '.join(tries)} device available here "
                       f"(use --arch cpu)")
