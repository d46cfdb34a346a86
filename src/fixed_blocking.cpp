// Eigen splits the inner dimension of a matrix product into blocks sized from the CPU's caches,
// which it queries at run time; the blocks decide the order of the sums. They are fixed here,
// when the library is loaded, to Eigen's own x86 defaults, so that a product sums in the same
// order on every CPU (docs/development.md, "Reproducibility").
#include <Eigen/Core>

namespace gisym {
namespace {

const bool blocking_fixed = (Eigen::setCpuCacheSizes(32 * 1024, 256 * 1024, 2 * 1024 * 1024), true);

}  // namespace
}  // namespace gisym
