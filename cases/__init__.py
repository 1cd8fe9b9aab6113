"""The built-in cases, one TOML file each; installed with the package as taichi_sph.cases."""
