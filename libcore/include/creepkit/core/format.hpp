#pragma once
// Numbers in error messages: the value exactly as it is (17 significant digits by default), so a message
// names the offending value precisely.
#include <string>

namespace creepkit::core {

std::string format_number(double x, int precision = 17);

}  // namespace creepkit::core
