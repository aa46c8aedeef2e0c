/* A MEX gateway to the generated C and the analysis, for GNU Octave and
 * MATLAB:
 *
 *     [M, C1, K0, K2] = whipple_mex(p)
 *     [status, message] = whipple_mex('validate', p)
 *     p = whipple_mex('benchmark')
 *     p = whipple_mex('read', 'bike.yml')
 *     lambda = whipple_mex('eigenvalues', p, speeds)   % n x 4, complex
 *     v_w = whipple_mex('weave_speed', p)
 *     v_c = whipple_mex('capsize_speed', p)
 *     ranges = whipple_mex('stable_speeds', p)         % k x 2, [low, high]
 *     ranges = whipple_mex('stable_speeds', p, v_max)
 *
 * p is a struct whose fields are those of whipple_parameters (w, c, lambda,
 * g, r_r, ... in SI units); the matrices come back as ordinary 2x2 Octave
 * and MATLAB matrices, rows the lean and steer equations (the gateway does
 * the transpose that the C's row-major order needs). The analysis commands
 * validate p as a parameter file is validated: a bad bicycle is an error
 * that names the parameter and the rule, not an Inf or a NaN. A range that
 * never ends has high = Inf (stable_speeds asks up to Inf unless v_max is
 * given); a bicycle without a weave or capsize speed gives [] for it.
 * Build with
 *
 *     cargo build --release -p whipple-capi
 *     mkoctfile --mex -Igenerated/c -Icapi/include examples/octave/whipple_mex.c \
 *         generated/c/whipple.c target/release/libwhipple_capi.a
 *
 * in Octave (in MATLAB: mex with the same arguments). */
#include <string.h>

#include "mex.h"
#include "whipple.h"
#include "whipple_analysis.h"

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

static const char *const commands =
    "benchmark, read, validate, eigenvalues, weave_speed, capsize_speed, stable_speeds "
    "(or a parameter struct alone for M, C1, K0, K2)";

/* A bike of the analysis from p, validated: an error names the rule. */
static whipple_bike *bike_of(const mxArray *s)
{
    whipple_parameters p;
    whipple_bike *bike = NULL;
    char message[512];
    from_struct(s, &p);
    if (whipple_bike_from_parameters((const double *)&p, 0, &bike, message, sizeof message) !=
        WHIPPLE_BIKE_OK) {
        mexErrMsgIdAndTxt("whipple:parameters", "%s", message);
    }
    return bike;
}

/* Fails the call with the analysis' last error, freeing the bike. */
static void fail(whipple_bike *bike, const char *what)
{
    char message[512];
    whipple_bike_last_error(message, sizeof message);
    whipple_bike_free(bike);
    mexErrMsgIdAndTxt("whipple:analysis", "%s: %s", what, message);
}

/* The weave or capsize speed: a scalar, or [] when the bicycle has none. */
static mxArray *critical_speed(const mxArray *s, int capsize)
{
    whipple_bike *bike = bike_of(s);
    double v = 0.0;
    int status = capsize ? whipple_bike_capsize_speed(bike, &v) : whipple_bike_weave_speed(bike, &v);
    if (status == WHIPPLE_BIKE_NONE) {
        whipple_bike_free(bike);
        return mxCreateDoubleMatrix(0, 0, mxREAL);
    }
    if (status != WHIPPLE_BIKE_OK) {
        fail(bike, capsize ? "capsize_speed" : "weave_speed");
    }
    whipple_bike_free(bike);
    return mxCreateDoubleScalar(v);
}

/* The eigenvalues at each speed: a complex n x 4 matrix. */
static mxArray *eigenvalues(const mxArray *s, const mxArray *speeds)
{
    whipple_bike *bike;
    size_t n, i, j;
    double *re, *im, *out_re, *out_im;
    mxArray *out;
    if (!mxIsDouble(speeds) || mxIsComplex(speeds)) {
        mexErrMsgIdAndTxt("whipple:input", "speeds: expected a real vector");
    }
    bike = bike_of(s);
    n = mxGetNumberOfElements(speeds);
    re = mxCalloc(4 * n + 1, sizeof *re);
    im = mxCalloc(4 * n + 1, sizeof *im);
    if (whipple_bike_eigenvalues(bike, mxGetPr(speeds), n, re, im, 4 * n) != WHIPPLE_BIKE_OK) {
        fail(bike, "eigenvalues");
    }
    whipple_bike_free(bike);
    out = mxCreateDoubleMatrix(n, 4, mxCOMPLEX);
    out_re = mxGetPr(out);
    out_im = mxGetPi(out);
    for (i = 0; i < n; i++) {
        for (j = 0; j < 4; j++) {
            out_re[j * n + i] = re[4 * i + j];
            out_im[j * n + i] = im[4 * i + j];
        }
    }
    mxFree(re);
    mxFree(im);
    return out;
}

/* The self-stable ranges up to v_max: a k x 2 matrix [low, high]. */
static mxArray *stable_speeds(const mxArray *s, double v_max)
{
    whipple_speed_range ranges[16];
    size_t count, i;
    mxArray *out;
    whipple_bike *bike = bike_of(s);
    if (whipple_bike_stable_speeds(bike, v_max, ranges, 16, &count) != WHIPPLE_BIKE_OK) {
        fail(bike, "stable_speeds");
    }
    whipple_bike_free(bike);
    out = mxCreateDoubleMatrix(count, 2, mxREAL);
    for (i = 0; i < count; i++) {
        mxGetPr(out)[i] = ranges[i].low;
        mxGetPr(out)[count + i] = ranges[i].high;
    }
    return out;
}

/* A Whipple parameter file, read and validated, as a parameter struct. */
static mxArray *read_file(const mxArray *path)
{
    char name[4096], message[1024];
    whipple_parameters p;
    whipple_bike *bike = NULL;
    int model = 0;
    if (!mxIsChar(path) || mxGetString(path, name, sizeof name) != 0) {
        mexErrMsgIdAndTxt("whipple:input", "read: expected a file name");
    }
    if (whipple_bike_read(name, 0, &bike, message, sizeof message) != WHIPPLE_BIKE_OK) {
        mexErrMsgIdAndTxt("whipple:parameters", "%s", message);
    }
    whipple_bike_model(bike, &model, NULL, NULL);
    if (model != WHIPPLE_BIKE_MODEL_WHIPPLE) {
        whipple_bike_free(bike);
        mexErrMsgIdAndTxt("whipple:input", "%s: not a Whipple bicycle (a leaning-rider set)", name);
    }
    whipple_bike_parameters(bike, (double *)&p);
    whipple_bike_free(bike);
    return to_struct(&p);
}

static void arguments(int nrhs, int low, int high, const char *usage)
{
    if (nrhs < low || nrhs > high) {
        mexErrMsgIdAndTxt("whipple:input", "usage: %s", usage);
    }
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    whipple_parameters p;
    double m[4], c1[4], k0[4], k2[4];
    char command[32] = "";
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
    if (strcmp(command, "read") == 0) {
        arguments(nrhs, 2, 2, "p = whipple_mex('read', path)");
        plhs[0] = read_file(prhs[1]);
        return;
    }
    if (strcmp(command, "eigenvalues") == 0) {
        arguments(nrhs, 3, 3, "lambda = whipple_mex('eigenvalues', p, speeds)");
        plhs[0] = eigenvalues(prhs[1], prhs[2]);
        return;
    }
    if (strcmp(command, "weave_speed") == 0 || strcmp(command, "capsize_speed") == 0) {
        arguments(nrhs, 2, 2, "v = whipple_mex('weave_speed' or 'capsize_speed', p)");
        plhs[0] = critical_speed(prhs[1], command[0] == 'c');
        return;
    }
    if (strcmp(command, "stable_speeds") == 0) {
        double v_max = mxGetInf();
        arguments(nrhs, 2, 3, "ranges = whipple_mex('stable_speeds', p [, v_max])");
        if (nrhs == 3) {
            if (!mxIsDouble(prhs[2]) || mxGetNumberOfElements(prhs[2]) != 1) {
                mexErrMsgIdAndTxt("whipple:input", "v_max: expected a real scalar");
            }
            v_max = mxGetScalar(prhs[2]);
        }
        plhs[0] = stable_speeds(prhs[1], v_max);
        return;
    }
    if (nrhs >= 1 && mxIsChar(prhs[0])) {
        mexErrMsgIdAndTxt("whipple:input", "unknown command '%s': the commands are %s", command, commands);
    }
    if (nrhs != 1) {
        mexErrMsgIdAndTxt("whipple:input", "usage: [M, C1, K0, K2] = whipple_mex(p); the commands are %s", commands);
    }
    from_struct(prhs[0], &p);
    whipple_canonical(&p, m, c1, k0, k2);
    plhs[0] = matrix(m);
    if (nlhs > 1) plhs[1] = matrix(c1);
    if (nlhs > 2) plhs[2] = matrix(k0);
    if (nlhs > 3) plhs[3] = matrix(k2);
}
