/* The symmetric pair pass of benchmarks/symmetric_lanes.py, in C, to measure what the pass
 * costs outside Taichi (gcc -O3 -march=native, OpenMP over the strips of one parity).
 * The same pair terms as that script's ``factors`` (Wendland C2 at h, continuity with
 * density diffusion, XSPH, pressure and laminar viscosity, the time step's mu; eqs. 6-7 of
 * the paper, docs/references.md), the same pairs in the same order. The constants come from
 * the compiler's command line (-DH=... etc., set by symmetric_lanes.py). */
#include <math.h>

#define SIGMA (7.0f / (4.0f * 3.14159265358979f * H * H))
#define PHI2 (0.01f * H * H)

static inline void both(int i, int j, const float *x, const float *u, const float *rho,
                        const float *P, const float *m, const float *V, float *drho,
                        float *xs, float *a, float *mu)
{
    float rx = x[2 * i] - x[2 * j], ry = x[2 * i + 1] - x[2 * j + 1];
    float r2 = rx * rx + ry * ry;
    if (!(r2 > 0.0f && r2 < 4.0f * H * H))
        return;
    float inv_r = 1.0f / sqrtf(r2), r = r2 * inv_r, q = r / H;
    float s = fmaxf(1.0f - 0.5f * q, 0.0f), s3 = s * s * s;
    float w = SIGMA * s3 * s * (2.0f * q + 1.0f);
    float dw = -5.0f * SIGMA / H * q * s3 * inv_r;
    float gx = dw * rx, gy = dw * ry;
    float inv_r2_phi2 = 1.0f / (r2 + PHI2), inv_rhobar = 2.0f / (rho[i] + rho[j]);
    float ux = u[2 * i] - u[2 * j], uy = u[2 * i + 1] - u[2 * j + 1];
    float r_dot_gW = rx * gx + ry * gy;
    float f_d = ux * gx + uy * gy;                                     /* eq. 6 */
    float f_diff = 2.0f * DELTA * H * C0 * (rho[i] - rho[j] + RHO0 * G * ry / (C0 * C0))
                   * r_dot_gW * inv_r2_phi2;                           /* delta-SPH */
    float xs_x = -inv_rhobar * w * ux, xs_y = -inv_rhobar * w * uy;   /* XSPH */
    float visc = 2.0f * NU * inv_rhobar * r_dot_gW * inv_r2_phi2;     /* laminar */
    float a_x = -(P[i] + P[j]) * gx + visc * ux, a_y = -(P[i] + P[j]) * gy + visc * uy;
    float f_mu = fabsf(ux * rx + uy * ry) * inv_r2_phi2;
    drho[i] += m[j] * f_d + V[j] * f_diff;
    drho[j] += m[i] * f_d - V[i] * f_diff;
    xs[2 * i] += m[j] * xs_x;
    xs[2 * i + 1] += m[j] * xs_y;
    xs[2 * j] -= m[i] * xs_x;
    xs[2 * j + 1] -= m[i] * xs_y;
    a[2 * i] += m[j] * a_x;
    a[2 * i + 1] += m[j] * a_y;
    a[2 * j] -= m[i] * a_x;
    a[2 * j + 1] -= m[i] * a_y;
    mu[i] = fmaxf(mu[i], f_mu);
    mu[j] = fmaxf(mu[j], f_mu);
}

/* One column of cells: each particle's pairs with the particles after it in its column (up
 * to C cells above) and in the C columns to its right (C cells below to C above). */
static void column(int col, int ny, int n_cols, const int *cy, const int *st, const float *x,
                   const float *u, const float *rho, const float *P, const float *m,
                   const float *V, float *drho, float *xs, float *a, float *mu)
{
    for (int i = st[col * ny]; i < st[(col + 1) * ny]; i++) {
        for (int j = i + 1; j < st[col * ny + cy[i] + C + 1]; j++)
            both(i, j, x, u, rho, P, m, V, drho, xs, a, mu);
        for (int c = 1; c <= C && col + c < n_cols; c++) {
            int cell = (col + c) * ny + cy[i];
            for (int j = st[cell - C]; j < st[cell + C + 1]; j++)
                both(i, j, x, u, rho, P, m, V, drho, xs, a, mu);
        }
    }
}

/* Both parities of strips two columns wide, as the solver runs them: the strips of one
 * parity share no particle, so they run in parallel without atomics. */
void symmetric(int n, int ny, int n_cols, const int *cy, const int *st, const float *x,
               const float *u, const float *rho, const float *P, const float *m,
               const float *V, float *drho, float *xs, float *a, float *mu)
{
    for (int i = 0; i < n; i++) {
        drho[i] = 0.0f;
        xs[2 * i] = xs[2 * i + 1] = 0.0f;
        a[2 * i] = 0.0f;
        a[2 * i + 1] = -G;
        mu[i] = 0.0f;
    }
    int n_strips = (n_cols + 1) / 2;
    for (int parity = 0; parity < 2; parity++) {
#pragma omp parallel for schedule(static)
        for (int s = parity; s < n_strips; s += 2)
            for (int col = 2 * s; col < 2 * s + 2 && col < n_cols; col++)
                column(col, ny, n_cols, cy, st, x, u, rho, P, m, V, drho, xs, a, mu);
    }
}
