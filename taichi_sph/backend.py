"""Starting Taichi on the backend the user asked for, without the crashes of this machine:
``ti.gpu``, ``ti.opengl`` and ``ti.gles`` segfault inside the availability check where there
is no GPU (shared/TAICHI_NOTES.md), so 'gpu' tries CUDA, then Vulkan, and reports which it got;
an arch that is not available is an error, not a silent fall-back to the CPU."""

import os

ARCHES = ("cpu", "gpu", "cuda", "vulkan")


class BackendError(RuntimeError):
    pass


def init_taichi(arch: str = "cpu", threads: int | None = None, precision: str = "f32",
                quiet: bool = True) -> str:
    """ti.init on the chosen arch; returns the name of the arch Taichi runs on."""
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
