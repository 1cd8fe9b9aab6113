"""What a particle is: the codes stored in the ``kind`` field and in every snapshot."""

from enum import IntEnum


class Kind(IntEnum):
    INACTIVE = -1  # an unused ghost slot
    FLUID = 0
    WALL = 1       # a fixed boundary particle (Lennard-Jones force only)
    PADDLE = 2     # a boundary particle of the moving paddle
    GHOST = 3      # a fluid particle's mirror image across a wall
