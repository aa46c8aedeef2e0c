/* A MEX gateway to the generated C, for GNU Octave and MATLAB:
 *
 *     [M, C1, K0, K2] = whipple_mex(p)
 *     [status, message] = whipple_mex('validate', p)
 *     p = whipple_mex('benchmark')
 *
 * p is a struct whose fields are those of whipple_parameters (w, c, lambda,
 * g, r_r, ... in SI units); the matrices come back as ordinary 2x2 Octave
 * and MATLAB matrices, rows the lean and steer equations (the gateway does
 * the transpose that the C's row-major order needs). Build with
 *
 *     mkoctfile --mex -Igenerated/c examples/octave/whipple_mex.c generated/c/whipple.c
 *
 * in Octave, or mex -Igenerated/c examples/octave/whipple_mex.c generated/c/whipple.c
 * in MATLAB. */
#include <string.h>

#include "mex.h"
#include "whipple.h"

#define FIELD_COUNT 26

static const char *const fields[FIELD_COUNT] = {
    "w",     "c",     "lambda", "g",     "r_r",   "m_r",   "i_rxx", "i_ryy", "x_b",
    "z_b",   "m_b",   "i_bxx",  "i_byy", "i_bzz", "i_bxz", "x_h",   "z_h",   "m_h",
    "i_hxx", "i_hyy", "i_hzz",  "i_hxz", "r_f",   "m_f",   "i_fxx", "i_fyy",
};

/* The fields of p in struct order (whipple_parameters is 26 doubles). */
static double *slot(whipple_parameters *p, int i)
{
    return (double *)p + i;
}

static void from_struct(const mxArray *s, whipple_parameters *p)
{
    int i;
    if (!mxIsStruct(s) || mxGetNumberOfElements(s) != 1) {
        mexErrMsgIdAndTxt("whipple:input", "expected one parameter struct");
    }
    for (i = 0; i < FIELD_COUNT; i++) {
        const mxArray *v = mxGetField(s, 0, fields[i]);
        if (v == NULL || !mxIsDouble(v) || mxGetNumberOfElements(v) != 1) {
            mexErrMsgIdAndTxt("whipple:input", "field %s: expected a real scalar", fields[i]);
        }
        *slot(p, i) = mxGetScalar(v);
    }
}

static mxArray *to_struct(whipple_parameters *p)
{
    mxArray *s = mxCreateStructMatrix(1, 1, FIELD_COUNT, (const char **)fields);
    int i;
    for (i = 0; i < FIELD_COUNT; i++) {
        mxSetField(s, 0, fields[i], mxCreateDoubleScalar(*slot(p, i)));
    }
    return s;
}

/* A 2x2 matrix from the C's row-major double[4] (mxArrays are column-major). */
static mxArray *matrix(const double x[4])
{
    mxArray *a = mxCreateDoubleMatrix(2, 2, mxREAL);
    double *d = mxGetPr(a);
    d[0] = x[0]; /* (1,1) phi-phi */
    d[1] = x[2]; /* (2,1) delta-phi */
    d[2] = x[1]; /* (1,2) phi-delta */
    d[3] = x[3]; /* (2,2) delta-delta */
    return a;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    whipple_parameters p;
    double m[4], c1[4], k0[4], k2[4];
    char command[16] = "";
    if (nrhs >= 1 && mxIsChar(prhs[0])) {
        mxGetString(prhs[0], command, sizeof command);
    }
    if (strcmp(command, "benchmark") == 0) {
        whipple_benchmark_parameters(&p);
        plhs[0] = to_struct(&p);
        return;
    }
    if (strcmp(command, "validate") == 0) {
        char message[512];
        if (nrhs != 2) {
            mexErrMsgIdAndTxt("whipple:input", "usage: [status, message] = whipple_mex('validate', p)");
        }
        from_struct(prhs[1], &p);
        plhs[0] = mxCreateDoubleScalar(whipple_validate(&p, message, sizeof message));
        if (nlhs > 1) {
            plhs[1] = mxCreateString(message);
        }
        return;
    }
    if (nrhs != 1) {
        mexErrMsgIdAndTxt("whipple:input", "usage: [M, C1, K0, K2] = whipple_mex(p)");
    }
    from_struct(prhs[0], &p);
    whipple_canonical(&p, m, c1, k0, k2);
    plhs[0] = matrix(m);
    if (nlhs > 1) plhs[1] = matrix(c1);
    if (nlhs > 2) plhs[2] = matrix(k0);
    if (nlhs > 3) plhs[3] = matrix(k2);
}
