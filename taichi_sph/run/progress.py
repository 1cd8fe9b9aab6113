"""Progress of a long run: a live bar in a terminal (tqdm), one line per tenth of the run in
logs and CI, nothing when disabled."""

import sys

from tqdm import tqdm


class Progress:
    def __init__(self, t_end: float, t_start: float = 0.0, enabled: bool | None = None):
        self.t_end = t_end
        self.tty = sys.stderr.isatty() if enabled is None else enabled
        self.quiet = enabled is False
        self.bar = None
        if self.tty and not self.quiet:
            self.bar = tqdm(total=t_end, initial=t_start, unit="s(sim)", file=sys.stderr,
                            bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}"
                            "{postfix}]", dynamic_ncols=True, mininterval=0.5)
        self.next_log = (int(10 * t_start / t_end) + 1) * t_end / 10

    def update(self, t, steps, dt, n_fluid, wall_seconds):
        rate = n_fluid * steps / max(wall_seconds, 1e-9)
        if self.bar is not None:
            self.bar.n = min(t, self.t_end)
            self.bar.set_postfix_str(f"step {steps}, dt {dt:.2e} s, {rate / 1e6:.2f} M p-steps/s",
                                     refresh=False)
            self.bar.refresh() if self.bar.n >= self.t_end else self.bar.update(0)
        elif not self.quiet and t >= self.next_log - 1e-12:
            print(f"  t = {t:.3f} / {self.t_end:g} s, step {steps}, dt {dt:.2e} s, "
                  f"{rate / 1e6:.2f} M particle-steps/s", file=sys.stderr, flush=True)
            self.next_log += self.t_end / 10

    def close(self):
        if self.bar is not None:
            self.bar.close()
