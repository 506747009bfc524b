// eigen_slerp.cpp -- the Eigen side of bench_curve.c's side-by-side rows,
// compiled only when Eigen 3 is found. Plain loops over arrays of
// {x, y, z, w} doubles (Eigen's Quaterniond storage order), so the only
// difference from the rotkit rows is the slerp itself.
#include <Eigen/Geometry>
#include <cstddef>

extern "C" {

void rotkit_bench_eigen_slerp(const double *a, const double *b, const double *t, size_t n,
                              double *out);
void rotkit_bench_eigen_resample(const double *times, const double *keys, size_t nk,
                                 const double *ts, size_t ns, double *out);

// out[i] = a[i].slerp(t[i], b[i]).
void rotkit_bench_eigen_slerp(const double *a, const double *b, const double *t, size_t n,
                              double *out)
{
    for (size_t i = 0; i < n; i++) {
        Eigen::Map<const Eigen::Quaterniond> qa(a + 4 * i), qb(b + 4 * i);
        Eigen::Map<Eigen::Quaterniond> qo(out + 4 * i);
        qo = qa.slerp(t[i], qb);
    }
}

// Piecewise slerp resampling the way users write it with Eigen: for each
// sorted sample time, advance the segment index, then one Quaterniond::slerp.
void rotkit_bench_eigen_resample(const double *times, const double *keys, size_t nk,
                                 const double *ts, size_t ns, double *out)
{
    size_t i = 1;
    for (size_t k = 0; k < ns; k++) {
        double tk = ts[k];
        while (i < nk - 1 && tk >= times[i])
            i++;
        double u = (tk - times[i - 1]) / (times[i] - times[i - 1]);
        Eigen::Map<const Eigen::Quaterniond> q0(keys + 4 * (i - 1)), q1(keys + 4 * i);
        Eigen::Map<Eigen::Quaterniond> qo(out + 4 * k);
        qo = q0.slerp(u, q1);
    }
}

}  // extern "C"
