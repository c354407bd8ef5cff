/* The f64 reference: atan2l in long double. On x86-64 Linux that is the x87 80-bit format
 * (64-bit significand) and glibc's atan2l is the `fpatan` instruction, whose error Intel bounds
 * by 1 ulp of the 64-bit significand, i.e. 2^-11 ulp of f64. The result is returned as a
 * double-word hi + lo (hi = the long double rounded to double, lo = the remainder, exact). */
#include <float.h>
#include <math.h>

int reference_mant_dig(void) { return LDBL_MANT_DIG; }

void reference_atan2(double y, double x, double *hi, double *lo) {
    long double r = atan2l((long double)y, (long double)x);
    double h = (double)r;
    *hi = h;
    *lo = (double)(r - (long double)h);
}

/* The error of `ours` in units of `ulp`, in long double: (ours - atan2l(y, x)) / ulp. The
 * double-word above cannot carry the remainder of a subnormal result (it is below 2^-1074). */
double reference_error(double y, double x, double ours, double ulp) {
    long double r = atan2l((long double)y, (long double)x);
    return (double)(((long double)ours - r) / (long double)ulp);
}
