#include "creepkit/core/format.hpp"

#include <sstream>

namespace creepkit::core {

std::string format_number(double x, int precision) {
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

}  // namespace creepkit::core
