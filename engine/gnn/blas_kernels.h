#pragma once
/// Which kernels the BLAS under LibTorch runs the network's matrix products on, for reports.
///
/// OpenBLAS picks its kernels by processor when it loads, unless OPENBLAS_CORETYPE names them.
/// The choice moves every figure of the network (docs/BENCHMARKS.md, "The BLAS kernels and the
/// counted products": on this project's AMD EPYC machine a network update costs about a quarter
/// less on the AVX-512 kernels than on the AVX2 ones), so `sgfusion bench` prints it beside them.

#include <string>

namespace sgf::gnn {

/// The BLAS kernels in use.
struct BlasKernels {
    std::string library;  ///< "OpenBLAS 0.3.21", or "not OpenBLAS" when it is another BLAS
    std::string core;     ///< OpenBLAS's kernel set ("Cooperlake", "Haswell", ...); "" if unknown
    std::string forced;   ///< OPENBLAS_CORETYPE when set (the kernels were named, not detected)
};

/// The kernels the loaded BLAS uses now.
BlasKernels CurrentBlasKernels();

/// One line for reports, e.g. "OpenBLAS 0.3.21, Haswell kernels (OPENBLAS_CORETYPE=Haswell)"
/// or "OpenBLAS 0.3.21, Cooperlake kernels (detected)".
std::string DescribeBlasKernels(const BlasKernels& k);

}  // namespace sgf::gnn
