#include "swarmsweep/world/norm_bound.hpp"

#include <cmath>
#include <limits>

namespace swarmsweep::world {

NormBound::NormBound(double limit) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (std::isnan(limit)) {  // every comparison with NaN is false
    max_squared_ = std::numeric_limits<double>::quiet_NaN();
  } else if (limit < 0) {  // a root is never below 0
    max_squared_ = -inf;
  } else if (limit == inf) {
    max_squared_ = inf;
  } else {
    double q = limit * limit;  // within an ulp or two of the answer
    while (std::sqrt(q) > limit) q = std::nextafter(q, -inf);
    for (double up = std::nextafter(q, inf); std::sqrt(up) <= limit; up = std::nextafter(q, inf)) q = up;
    max_squared_ = q;
  }
}

}  // namespace swarmsweep::world
