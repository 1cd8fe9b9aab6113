"""Water-wave theory in plain numpy: dispersion and Stokes waves, the piston wavemaker's
motion, and the empirical breaker formulas the paper compares with."""
