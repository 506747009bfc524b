// eigen_many.cpp -- the Eigen baseline of bench_many.c (issue 12's "100
// curves at one time" target), compiled only when Eigen 3 is found: k
// piecewise-slerp curves over the same keys and times as the rotkit
// curves, each with a cached segment index advanced as the time grows (the
// loop an engine writes around Quaterniond::slerp), one Quaterniond::slerp
// per curve and frame.
#include <Eigen/Geometry>
#include <cstddef>

extern "C" {

void rotkit_bench_eigen_many(const double *const *times, const double *const *keys,
                             const size_t *nk, size_t k, double t, size_t *seg, double *out);

// out[4c..4c+3] = curve c at time t (times inside each curve's domain).
void rotkit_bench_eigen_many(const double *const *times, const double *const *keys,
                             const size_t *nk, size_t k, double t, size_t *seg, double *out)
{
    for (size_t c = 0; c < k; c++) {
        const double *tc = times[c];
        size_t i = seg[c];
        if (t < tc[i])
            i = 0;
        while (i + 2 < nk[c] && t >= tc[i + 1])
            i++;
        seg[c] = i;
        double u = (t - tc[i]) / (tc[i + 1] - tc[i]);
        Eigen::Map<const Eigen::Quaterniond> q0(keys[c] + 4 * i), q1(keys[c] + 4 * (i + 1));
        Eigen::Map<Eigen::Quaterniond> qo(out + 4 * c);
        qo = q0.slerp(u, q1);
    }
}

}  // extern "C"
