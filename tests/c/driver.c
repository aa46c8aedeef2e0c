/* Test driver for the generated C: reads one bicycle per line (the 26
 * parameters in struct order) and prints M, C1, K0, K2 from
 * whipple_canonical, then the 16 per-entry functions, (5.2), the 25
 * characteristic coefficients a[k][j] and the capsize speed squared, all %.17g,
 * then whether whipple_capsize_speed finds one (1 or 0) and what it gives
 * (-1 where it leaves the speed alone).
 * With the argument "benchmark" it prints whipple_benchmark() and
 * whipple_benchmark_parameters() instead; with "validate", for each bicycle
 * read, the status of whipple_validate, a tab and its message; with
 * "batch", all bicycles read (at most 4096) through whipple_canonical_many
 * and whipple_characteristic_many, their 16 + 25 numbers per line; with
 * "gradient", for each bicycle the 26 x 16 numbers of
 * whipple_canonical_gradient and the 26 x 25 of
 * whipple_characteristic_gradient; with "principal", sets of the 33
 * principal parameters converted by whipple_principal_to_benchmark and
 * whipple_principal_jacobian; with "rider_lean", leaning-rider sets through
 * whipple_rider_lean_canonical; with "rider_nonlinear", leaning-rider sets,
 * states and torques through whipple_rider_lean_state_rate and
 * whipple_rider_lean_energy. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "whipple.h"

typedef double (*entry_fn)(const whipple_parameters *);

static const entry_fn entries[16] = {
    whipple_m_phi_phi,   whipple_m_phi_delta,   whipple_m_delta_phi,   whipple_m_delta_delta,
    whipple_c1_phi_phi,  whipple_c1_phi_delta,  whipple_c1_delta_phi,  whipple_c1_delta_delta,
    whipple_k0_phi_phi,  whipple_k0_phi_delta,  whipple_k0_delta_phi,  whipple_k0_delta_delta,
    whipple_k2_phi_phi,  whipple_k2_phi_delta,  whipple_k2_delta_phi,  whipple_k2_delta_delta,
};

int main(int argc, char **argv)
{
    whipple_parameters p;
    double *f[26];
    double m[4], c1[4], k0[4], k2[4], a[5][5];
    int i, j;

    f[0] = &p.w; f[1] = &p.c; f[2] = &p.lambda; f[3] = &p.g; f[4] = &p.r_r; f[5] = &p.m_r;
    f[6] = &p.i_rxx; f[7] = &p.i_ryy; f[8] = &p.x_b; f[9] = &p.z_b; f[10] = &p.m_b;
    f[11] = &p.i_bxx; f[12] = &p.i_byy; f[13] = &p.i_bzz; f[14] = &p.i_bxz; f[15] = &p.x_h;
    f[16] = &p.z_h; f[17] = &p.m_h; f[18] = &p.i_hxx; f[19] = &p.i_hyy; f[20] = &p.i_hzz;
    f[21] = &p.i_hxz; f[22] = &p.r_f; f[23] = &p.m_f; f[24] = &p.i_fxx; f[25] = &p.i_fyy;

    if (argc > 1 && strcmp(argv[1], "benchmark") == 0) {
        p = whipple_benchmark();
        for (i = 0; i < 26; i++) {
            printf("%.17g%c", *f[i], i == 25 ? '\n' : ' ');
        }
        whipple_benchmark_parameters(&p);
        for (i = 0; i < 26; i++) {
            printf("%.17g%c", *f[i], i == 25 ? '\n' : ' ');
        }
        return 0;
    }
    if (argc > 1 && strcmp(argv[1], "control") == 0) {
        double n[4][3][3], r[5], a16[16], b8[8];
        int k;
        for (;;) {
            for (i = 0; i < 26; i++) {
                if (scanf("%lf", f[i]) != 1) {
                    return i == 0 ? 0 : 1;
                }
            }
            whipple_transfer_numerators(&p, n);
            whipple_steer_controllability(&p, r);
            whipple_state_space(&p, 3.0, a16, b8);
            for (i = 0; i < 4; i++)
                for (j = 0; j < 3; j++)
                    for (k = 0; k < 3; k++) printf("%.17g ", n[i][j][k]);
            for (i = 0; i < 5; i++) printf("%.17g ", r[i]);
            for (i = 0; i < 16; i++) printf("%.17g ", a16[i]);
            for (i = 0; i < 8; i++) printf("%.17g%c", b8[i], i == 7 ? '\n' : ' ');
        }
    }
    if (argc > 1 && strcmp(argv[1], "batch") == 0) {
        static whipple_parameters all[4096];
        static double k4[4096][4][4], k5[4096][5][5];
        size_t n = 0, b;
        for (;;) {
            for (i = 0; i < 26; i++) {
                if (scanf("%lf", f[i]) != 1) {
                    break;
                }
            }
            if (i < 26 || n == 4096) {
                break;
            }
            all[n++] = p;
        }
        whipple_canonical_many(n, all, k4);
        whipple_characteristic_many(n, all, k5);
        for (b = 0; b < n; b++) {
            for (i = 0; i < 16; i++) printf("%.17g ", k4[b][i / 4][i % 4]);
            for (i = 0; i < 25; i++) printf("%.17g%c", k5[b][i / 5][i % 5], i == 24 ? '\n' : ' ');
        }
        return 0;
    }
    if (argc > 1 && strcmp(argv[1], "gradient") == 0) {
        static double g4[26][4][4], g5[26][5][5];
        for (;;) {
            for (i = 0; i < 26; i++) {
                if (scanf("%lf", f[i]) != 1) {
                    return i == 0 ? 0 : 1;
                }
            }
            whipple_canonical_gradient(&p, g4);
            whipple_characteristic_gradient(&p, g5);
            for (i = 0; i < 26 * 16; i++) printf("%.17g ", g4[i / 16][i / 4 % 4][i % 4]);
            for (i = 0; i < 26 * 25; i++) printf("%.17g%c", g5[i / 25][i / 5 % 5][i % 5], i == 26 * 25 - 1 ? '\n' : ' ');
        }
    }
    if (argc > 1 && strcmp(argv[1], "principal") == 0) {
        /* The 33 principal parameters in struct order, one set per line:
         * the 26 benchmark parameters, then the 26 x 33 Jacobian. */
        static double jac[26][33];
        double v[33];
        whipple_principal q;
        if (sizeof q != sizeof v) return 2;
        for (;;) {
            for (i = 0; i < 33; i++) {
                if (scanf("%lf", &v[i]) != 1) {
                    return i == 0 ? 0 : 1;
                }
            }
            memcpy(&q, v, sizeof q);
            whipple_principal_to_benchmark(&q, &p);
            whipple_principal_jacobian(&q, jac);
            for (i = 0; i < 26; i++) printf("%.17g ", *f[i]);
            for (i = 0; i < 26 * 33; i++) printf("%.17g%c", jac[i / 33][i % 33], i == 26 * 33 - 1 ? '\n' : ' ');
        }
    }
    if (argc > 1 && strcmp(argv[1], "rider_lean") == 0) {
        /* The 26 parameters, then the rider's 11 in struct order, one set
         * per line: M, C1, C0, K0, K2, Ks, each 9 numbers row-major. */
        whipple_rider_lean q;
        double *g[11];
        double out[6][9];
        g[0] = &q.m_g; g[1] = &q.x_g; g[2] = &q.z_g; g[3] = &q.i_gxx; g[4] = &q.i_gyy;
        g[5] = &q.i_gzz; g[6] = &q.i_gxz; g[7] = &q.x_j; g[8] = &q.z_j; g[9] = &q.k_r;
        g[10] = &q.c_r;
        for (;;) {
            for (i = 0; i < 26; i++) {
                if (scanf("%lf", f[i]) != 1) {
                    return i == 0 ? 0 : 1;
                }
            }
            q.bicycle = p;
            for (i = 0; i < 11; i++) {
                if (scanf("%lf", g[i]) != 1) return 1;
            }
            whipple_rider_lean_canonical(&q, out[0], out[1], out[2], out[3], out[4], out[5]);
            for (i = 0; i < 54; i++) printf("%.17g%c", out[i / 9][i % 9], i == 53 ? '\n' : ' ');
        }
    }
    if (argc > 1 && strcmp(argv[1], "rider_nonlinear") == 0) {
        /* Per line: the 26 parameters, the rider's 11, the 13 state
         * variables, the 4 torques. Prints the 13 rates and the energy. */
        whipple_rider_lean q;
        double *g[11];
        double state[13], torques[4], rate[13];
        g[0] = &q.m_g; g[1] = &q.x_g; g[2] = &q.z_g; g[3] = &q.i_gxx; g[4] = &q.i_gyy;
        g[5] = &q.i_gzz; g[6] = &q.i_gxz; g[7] = &q.x_j; g[8] = &q.z_j; g[9] = &q.k_r;
        g[10] = &q.c_r;
        for (;;) {
            for (i = 0; i < 26; i++) {
                if (scanf("%lf", f[i]) != 1) {
                    return i == 0 ? 0 : 1;
                }
            }
            q.bicycle = p;
            for (i = 0; i < 11; i++) {
                if (scanf("%lf", g[i]) != 1) return 1;
            }
            for (i = 0; i < 13; i++) {
                if (scanf("%lf", &state[i]) != 1) return 1;
            }
            for (i = 0; i < 4; i++) {
                if (scanf("%lf", &torques[i]) != 1) return 1;
            }
            whipple_rider_lean_state_rate(&q, state, torques, rate);
            for (i = 0; i < 13; i++) printf("%.17g ", rate[i]);
            printf("%.17g\n", whipple_rider_lean_energy(&q, state));
        }
    }
    if (argc > 1 && strcmp(argv[1], "nonlinear") == 0) {
        /* Per line: the 26 parameters, the 11 state variables, the 3
         * torques. Prints the 11 rates, the energy, the front contact's
         * height and slopes, the pitch at the state's lean and steer
         * (NaN when whipple_pitch fails), the reduced Jacobian's 25
         * entries row by row, and the equilibrium equations' 4 outputs. */
        double state[11], torques[3], rate[11], theta_b, jacobian[25], equilibrium[4];
        whipple_front front;
        for (;;) {
            for (i = 0; i < 26; i++) {
                if (scanf("%lf", f[i]) != 1) {
                    return i == 0 ? 0 : 1;
                }
            }
            for (i = 0; i < 11; i++) {
                if (scanf("%lf", &state[i]) != 1) return 1;
            }
            for (i = 0; i < 3; i++) {
                if (scanf("%lf", &torques[i]) != 1) return 1;
            }
            whipple_state_rate(&p, state, torques, rate);
            front = whipple_front_contact(&p, state[3], state[4], state[5]);
            if (whipple_pitch(&p, state[3], state[5], 0.0, &theta_b) != 0) theta_b = NAN;
            for (i = 0; i < 11; i++) printf("%.17g ", rate[i]);
            printf("%.17g %.17g %.17g %.17g %.17g %.17g", whipple_energy(&p, state), front.height,
                   front.slope[0], front.slope[1], front.slope[2], theta_b);
            whipple_reduced_jacobian(&p, state, torques, jacobian);
            for (i = 0; i < 25; i++) printf(" %.17g", jacobian[i]);
            whipple_equilibrium(&p, state, equilibrium);
            for (i = 0; i < 4; i++) printf(" %.17g", equilibrium[i]);
            printf("\n");
        }
    }
    if (argc > 1 && strcmp(argv[1], "validate") == 0) {
        char message[2048];
        for (;;) {
            for (i = 0; i < 26; i++) {
                if (scanf("%lf", f[i]) != 1) {
                    return i == 0 ? 0 : 1;
                }
            }
            printf("%d\t%s\n", whipple_validate(&p, message, sizeof message), message);
        }
    }
    for (;;) {
        for (i = 0; i < 26; i++) {
            if (scanf("%lf", f[i]) != 1) {
                return i == 0 ? 0 : 1;
            }
        }
        whipple_canonical(&p, m, c1, k0, k2);
        for (i = 0; i < 4; i++) printf("%.17g ", m[i]);
        for (i = 0; i < 4; i++) printf("%.17g ", c1[i]);
        for (i = 0; i < 4; i++) printf("%.17g ", k0[i]);
        for (i = 0; i < 4; i++) printf("%.17g ", k2[i]);
        for (i = 0; i < 16; i++) printf("%.17g ", entries[i](&p));
        printf("%.17g ", whipple_forward_inertia(&p));
        whipple_characteristic(&p, a);
        for (i = 0; i < 5; i++) {
            for (j = 0; j < 5; j++) {
                printf("%.17g ", a[i][j]);
            }
        }
        double vc = -1.0;
        int has = whipple_capsize_speed(&p, &vc);
        printf("%.17g %d %.17g\n", whipple_capsize_speed_squared(&p), has, vc);
    }
}
