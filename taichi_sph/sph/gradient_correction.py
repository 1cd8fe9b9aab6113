"""Kernel-gradient correction (Bonet & Lok 1999; docs/references.md 4.13): an option the paper
does not have, that makes the SPH gradient exact for a linear field on any particle
arrangement, disordered or cut off by a free surface.

On a disordered lattice sum_j V_j (f_j - f_i) grad_i W_ij is not grad f even for a linear f:

    sum_j V_j (f_j - f_i) grad_i W_ij = A_i grad f,   A_i = sum_j V_j grad_i W_ij (x) (x_j - x_i)

with A_i = I only on a perfect lattice inside the water. The corrected kernel gradient
L_i grad_i W_ij, L_i = A_i^-1, removes that error. In the pressure term of the momentum
equation (eq. 7) the matrices are crossed, as in SPHinXsys (docs/references.md 4.13):

    (P_i + P_j) grad_i W_ij  ->  (P_i L_j + P_j L_i) grad_i W_ij    (L_j = L_i for a ghost j)
                               = P_i (L_i + L_j) grad_i W_ij + (P_j - P_i) L_i grad_i W_ij

which stays antisymmetric in i and j, so the pair forces still cancel and momentum is kept:
the first part vanishes on a regular arrangement, the second is a first-order consistent
gradient of P. The artificial viscosity, symmetric in i and j, takes (L_i + L_j) / 2.

At the free surface half the support is empty, det A_i falls to about 1/4 and A_i^-1 would
double the surface particles' forces, so L_i blends from the identity (det A_i <= DET_LOW) to
A_i^-1 (det A_i >= DET_FULL): the correction acts inside the water, where the disorder is,
and leaves the surface layer to the plain kernel.
"""

import taichi as ti

DET_LOW = 0.5  # det A at or below this: a surface particle, L = I
DET_FULL = 0.8  # det A at or above this: a particle inside the water, L = A^-1


@ti.func
def moment_term(V_j, r_ij, gW):
    """Pair j's share of A_i: V_j grad_i W_ij (x) (x_j - x_i)."""
    return V_j * gW.outer_product(-r_ij)


@ti.func
def correction_matrix(A):
    """L_i from A_i: A^-1 inside the water, I at the surface, a linear blend between."""
    det = A.determinant()
    w = ti.math.clamp((det - DET_LOW) / (DET_FULL - DET_LOW), 0.0, 1.0)
    L = A * 0.0  # L = w A^-1 + (1 - w) I, in A's precision
    if w > 0.0:
        L = w * A.inverse()
    L[0, 0] += 1.0 - w
    L[1, 1] += 1.0 - w
    return L


@ti.func
def corrected_pressure_term(P_i, P_j, P_sym, L_i, L_j, gW):
    """(P_i L_j + P_j L_i) grad W_ij + P_sym (L_i + L_j) / 2 grad W_ij: the pressure term of
    eq. 7 with the corrected gradient; P_sym holds the pair terms symmetric in i and j
    (artificial viscosity, artificial pressure)."""
    return (P_i * L_j + P_j * L_i) @ gW + 0.5 * P_sym * ((L_i + L_j) @ gW)
