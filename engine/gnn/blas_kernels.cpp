#include "engine/gnn/blas_kernels.h"

#include <dlfcn.h>

#include <cstdlib>
#include <sstream>

namespace sgf::gnn {
namespace {

// OpenBLAS's own entry points, looked up at run time: LibTorch links the system BLAS through
// libblas.so.3, which Debian's alternatives may point at another implementation.
using NameFn = char* (*)();

std::string Call(const char* symbol) {
    const auto fn = reinterpret_cast<NameFn>(dlsym(RTLD_DEFAULT, symbol));
    const char* s = fn ? fn() : nullptr;
    return s ? std::string(s) : std::string();
}

}  // namespace

BlasKernels CurrentBlasKernels() {
    BlasKernels k;
    // "OpenBLAS 0.3.21 NO_LAPACKE DYNAMIC_ARCH ..." -> "OpenBLAS 0.3.21".
    std::istringstream config(Call("openblas_get_config"));
    std::string name, version;
    config >> name >> version;
    if (name.empty()) {
        k.library = "not OpenBLAS";
        return k;
    }
    k.library = version.empty() ? name : name + " " + version;
    k.core = Call("openblas_get_corename");
    if (const char* forced = std::getenv("OPENBLAS_CORETYPE")) k.forced = forced;
    return k;
}

std::string DescribeBlasKernels(const BlasKernels& k) {
    if (k.core.empty()) return k.library;
    return k.library + ", " + k.core + " kernels (" +
           (k.forced.empty() ? std::string("detected") : "OPENBLAS_CORETYPE=" + k.forced) + ")";
}

}  // namespace sgf::gnn
