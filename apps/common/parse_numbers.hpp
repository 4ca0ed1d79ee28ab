#pragma once
// Comma-separated number lists on the command line ("1,0,-0.5"): negative numbers cannot be confused with
// options that way. Throws std::invalid_argument naming the option and the bad token.
#include <string>
#include <vector>

namespace creepkit::app {

std::vector<double> parse_number_list(const std::string& text, const std::string& option,
                                      std::size_t expected = 0);

}  // namespace creepkit::app
