"""What a run means, from its run directory alone (plain numpy, no Taichi): free-surface
elevation, the Stokes check, surf-zone profiles, overturning and breaking."""
