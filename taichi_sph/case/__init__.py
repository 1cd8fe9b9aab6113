"""Cases: the schema of a case file, loading and checking it, the wave it asks for, and the
tank and initial particles it describes (plain Python and numpy, no Taichi)."""
