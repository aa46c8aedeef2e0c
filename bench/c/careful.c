/* Appendix A of Meijaard et al. (2007) written by hand the way a careful C
 * programmer would: every intermediate quantity (A.1)-(A.19) once, sin and
 * cos of lambda once, each formula as the paper prints it. The honest
 * anchor for whipple_canonical, the same code as tests/src/careful.rs. */

#include <math.h>

#include "whipple.h"

void careful_canonical(const whipple_parameters *p, double m[4], double c1[4], double k0[4],
                       double k2[4])
{
    const double s = sin(p->lambda), co = cos(p->lambda);
    /* (A.1)-(A.3) */
    const double m_t = p->m_r + p->m_b + p->m_h + p->m_f;
    const double x_t = (p->x_b * p->m_b + p->x_h * p->m_h + p->w * p->m_f) / m_t;
    const double z_t = (-p->r_r * p->m_r + p->z_b * p->m_b + p->z_h * p->m_h - p->r_f * p->m_f) / m_t;
    /* (A.4), (A.5) */
    const double i_txx = p->i_rxx + p->i_bxx + p->i_hxx + p->i_fxx + p->m_r * p->r_r * p->r_r +
                         p->m_b * p->z_b * p->z_b + p->m_h * p->z_h * p->z_h +
                         p->m_f * p->r_f * p->r_f;
    const double i_txz = p->i_bxz + p->i_hxz - p->m_b * p->x_b * p->z_b -
                         p->m_h * p->x_h * p->z_h + p->m_f * p->w * p->r_f;
    /* (A.6), (A.7) */
    const double i_rzz = p->i_rxx, i_fzz = p->i_fxx;
    const double i_tzz = i_rzz + p->i_bzz + p->i_hzz + i_fzz + p->m_b * p->x_b * p->x_b +
                         p->m_h * p->x_h * p->x_h + p->m_f * p->w * p->w;
    /* (A.8), (A.9) */
    const double m_a = p->m_h + p->m_f;
    const double x_a = (p->x_h * p->m_h + p->w * p->m_f) / m_a;
    const double z_a = (p->z_h * p->m_h - p->r_f * p->m_f) / m_a;
    /* (A.10)-(A.12) */
    const double dx_h = p->x_h - x_a, dz_h = p->z_h - z_a;
    const double dx_f = p->w - x_a, dz_f = -p->r_f - z_a;
    const double i_axx = p->i_hxx + p->i_fxx + p->m_h * dz_h * dz_h + p->m_f * dz_f * dz_f;
    const double i_axz = p->i_hxz - p->m_h * dx_h * dz_h - p->m_f * dx_f * dz_f;
    const double i_azz = p->i_hzz + i_fzz + p->m_h * dx_h * dx_h + p->m_f * dx_f * dx_f;
    /* (A.13)-(A.16) */
    const double u_a = (x_a - p->w - p->c) * co - z_a * s;
    const double i_all = m_a * u_a * u_a + i_axx * s * s + 2.0 * i_axz * s * co + i_azz * co * co;
    const double i_alx = -m_a * u_a * z_a + i_axx * s + i_axz * co;
    const double i_alz = m_a * u_a * x_a + i_axz * s + i_azz * co;
    /* (A.17)-(A.19) */
    const double mu = p->c / p->w * co;
    const double s_r = p->i_ryy / p->r_r, s_f = p->i_fyy / p->r_f, s_t = s_r + s_f;
    const double s_a = m_a * u_a + mu * m_t * x_t;
    /* (A.20), (A.22), (A.24), (A.26) */
    const double m_pd = i_alx + mu * i_txz, mz_t = m_t * z_t;
    m[0] = i_txx;
    m[1] = m_pd;
    m[2] = m_pd;
    m[3] = i_all + 2.0 * mu * i_alz + mu * mu * i_tzz;
    k0[0] = mz_t;
    k0[1] = -s_a;
    k0[2] = -s_a;
    k0[3] = -s_a * s;
    k2[0] = 0.0;
    k2[1] = (s_t - mz_t) * co / p->w;
    k2[2] = 0.0;
    k2[3] = (s_a + s_f * s) * co / p->w;
    c1[0] = 0.0;
    c1[1] = mu * s_t + s_f * co + i_txz / p->w * co - mu * mz_t;
    c1[2] = -(mu * s_t + s_f * co);
    c1[3] = i_alz / p->w * co + mu * (s_a + i_tzz / p->w * co);
}
