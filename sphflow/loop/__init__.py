"""The right-hand side: the scheme, the generated numba pair loop, neighbour search, particles, shifting."""
